// Tracking whole sequences: accuracy on a short clean walk, and what happens when the subject
// leaves.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <sstream>

#include "builtin_stages.h"
#include "captured_log.h"
#include "carved_body.h"
#include "poses.h"
#include "scene.h"
#include "voxcap/core/parallel.h"
#include "voxcap/eval/pose_error.h"
#include "voxcap/fitting/silhouette_rays.h"
#include "voxcap/io/dataset.h"
#include "voxcap/pipeline/runner.h"
#include "voxcap/synth/generator.h"
#include "voxcap/synth/rig_presets.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/tracking/tracker.h"

using namespace voxcap;

namespace {

// A synthetic capture of a built-in motion on he4 (synth defaults), written to `out`.
void makeDataset(const std::string& out, const std::string& motion, int frames) {
  SynthOptions o;
  o.motion = motion;
  o.frames = frames;
  o.out = out;
  generateDataset(o);
}

}  // namespace

TEST_CASE(
    "a short clean walk is tracked under 40 mm mean from its first pose, with or without "
    "the limb ICP",
    "[track_sequence]") {
  // The tracker alone (Sec. 4), started from the generator's first pose: initialisation is tested
  // on its own in init_test.cpp.
  const Motion motion = builtinMotion("walk", 60, 60);
  const test::CarvedBody capture(rigPreset("he4"));
  std::vector<double> means;
  for (bool limb_icp : {true, false}) {
    CAPTURE(limb_icp);
    TrackerOptions options;
    options.limb_icp = limb_icp;
    HierarchicalTracker tracker(options);
    tracker.reset(motion.frames[0], BodyModel::fromSkeleton(motion.frames[0]));
    double sum = 0;
    int n = 0;
    for (int f = 1; f < motion.frameCount(); ++f) {
      const LabelledCloud cloud = capture.carve(motion.frames[f]);
      const TrackResult r = tracker.track(cloud, test::gridOf(cloud));
      REQUIRE(r.ok);
      sum += poseErrorMm(motion.frames[f], r.pose);
      ++n;
    }
    CAPTURE(sum / n);
    CHECK(sum / n < 40.0);  // the figure; measured 30 mm either way
    means.push_back(sum / n);
  }
  CHECK(means[0] != means[1]);  // the option turns a step off
}

TEST_CASE("frames without the subject give empty rows and tracking resumes when it returns",
          "[track_sequence]") {
  test::TempDir dir;
  makeDataset(dir.file("ds"), "builtin:balance", 70);
  // The subject leaves for frames 20-29: empty masks in every camera.
  const Rig rig = rigPreset("he4");
  for (int f = 20; f < 30; ++f)
    for (const Camera& cam : rig.cameras)
      cv::imwrite(dir.file("ds/" + cam.name + "/silhouette/" + frameFileName(f)),
                  cv::Mat::zeros(cam.height, cam.width, CV_8UC1));
  Pipeline p = Pipeline::load(test::sourceDir() + "/pipelines/track.yaml", builtinStages());
  RunOptions run;
  run.out_dir = dir.file("out");
  run.progress = false;
  const RunSummary s = runPipeline(p, Dataset::open(dir.file("ds")), run);
  CHECK(s.frames_total == 70);
  const auto rows = readJointsCsv(dir.file("out/joints.csv"));
  REQUIRE(rows.size() == 70);
  CHECK_FALSE(rows[10].pose.empty());
  for (int f = 20; f < 30; ++f) CHECK(rows[f].pose.empty());
  int back = 0;
  for (int f = 40; f < 70; ++f) back += !rows[f].pose.empty();
  CHECK(back == 30);
  // And the poses after the return are near the truth again.
  const auto truth = readJointsCsv(dir.file("ds/joints.csv"));
  std::vector<PoseRow> late_truth(truth.begin() + 45, truth.end()),
      late(rows.begin() + 45, rows.end());
  const EvalResult e = evaluatePoses(late_truth, late);
  CAPTURE(e.mean_mm);
  CHECK(e.mean_mm < 120.0);
}

namespace {

// A 120-frame walk on he4 with its truth, and the default pipeline's per-frame errors on it (run
// once; the fault tests compare against it).
struct CleanRun {
  test::TempDir dir;
  std::vector<double> error_mm;  // per frame, NaN where no pose
};

// Per frame of the truth, the estimate's error (NaN where it has no pose for that frame).
std::vector<double> perFrameErrors(const std::string& truth_csv, const std::string& joints_csv) {
  const auto truth = readJointsCsv(truth_csv), est = readJointsCsv(joints_csv);
  std::vector<double> e(truth.size(), std::nan(""));
  for (const PoseRow& row : est)
    if (row.frame >= 0 && row.frame < static_cast<int>(truth.size()) && !row.pose.empty())
      e[row.frame] = poseErrorMm(truth[row.frame].pose, row.pose);
  return e;
}

std::vector<double> runTrack(const std::string& dataset, const std::string& out) {
  Pipeline p = Pipeline::load(test::sourceDir() + "/pipelines/track.yaml", builtinStages());
  RunOptions run;
  run.out_dir = out;
  run.progress = false;
  runPipeline(p, Dataset::open(dataset), run);
  return perFrameErrors(dataset + "/joints.csv", out + "/joints.csv");
}

void makeWalk(const std::string& out) { makeDataset(out, "builtin:walk", 120); }

const CleanRun& cleanRun() {
  static CleanRun run = [] {
    CleanRun r;
    makeWalk(r.dir.file("ds"));
    r.error_mm = runTrack(r.dir.file("ds"), r.dir.file("out"));
    return r;
  }();
  return run;
}

double meanOver(const std::vector<double>& e, int from, int to, int* missing) {
  double sum = 0;
  int n = 0;
  *missing = 0;
  for (int f = from; f < to; ++f) std::isnan(e[f]) ? ++*missing : (sum += e[f], ++n);
  return n ? sum / n : std::nan("");
}

}  // namespace

// Faults during tracking (issue 9): each is compared with the same walk tracked without the fault.
// Measured: dark camera 30.8 mm during (clean 26.0), 30.2 after (clean 29.9); corrupted silhouettes
// (all 10 frames skipped, re-initialised on frame 40) 34.0 mm over frames 70-120 (clean 31.5; clean
// tracked from frame 40: 34.6).
TEST_CASE("a forearm hidden for 20 frames is tracked again within 15 frames of its return",
          "[track_sequence]") {
  // A walk on he4; frames 40-59 lose the left forearm and hand in every camera (a band over the
  // projected elbow-to-fingertip segment, 14 cm wide), as an occlusion or a colour clash would.
  test::TempDir dir;
  makeDataset(dir.file("ds"), "builtin:walk", 120);
  const auto dataset = Dataset::open(dir.file("ds"));
  const Rig rig = dataset->rig();
  const std::vector<PoseRow> truth = readJointsCsv(dir.file("ds/joints.csv"));
  constexpr int kHiddenFrom = 40, kHiddenTo = 60, kBack = 15;
  int removed = 1 << 30;  // the fewest pixels the band took from a mask
  for (int f = kHiddenFrom; f < kHiddenTo; ++f) {
    const Skeleton& t = truth[f].pose;
    const Eigen::Vector3d tip = t[Joint::LWrist] + 0.6 * (t[Joint::LWrist] - t[Joint::LElbow]);
    for (const Camera& cam : rig.cameras) {
      const std::string file = dir.file("ds/" + cam.name + "/silhouette/" + frameFileName(f));
      cv::Mat mask = cv::imread(file, cv::IMREAD_GRAYSCALE);
      const auto a = cam.project(t[Joint::LElbow]), b = cam.project(tip);
      REQUIRE(a);
      REQUIRE(b);
      const double depth = cam.toCamera(t[Joint::LWrist]).z();
      const int width = static_cast<int>(std::ceil(cam.K(0, 0) * 0.14 / depth));
      const int before = cv::countNonZero(mask);
      cv::line(mask, cv::Point(static_cast<int>(a->x()), static_cast<int>(a->y())),
               cv::Point(static_cast<int>(b->x()), static_cast<int>(b->y())), cv::Scalar(0), width);
      removed = std::min(removed, before - cv::countNonZero(mask));
      cv::imwrite(file, mask);
    }
  }
  REQUIRE(removed > 100);  // the forearm is gone in every view (measured: the wrist 36 cm off then)
  Pipeline p = Pipeline::load(test::sourceDir() + "/pipelines/track.yaml", builtinStages());
  RunOptions run;
  run.out_dir = dir.file("out");
  run.progress = false;
  runPipeline(p, dataset, run);
  const auto rows = readJointsCsv(dir.file("out/joints.csv"));
  REQUIRE(rows.size() == 120);
  auto wristOff = [&](int f) {
    return rows[f].pose.empty()
               ? 1e9
               : (rows[f].pose[Joint::LWrist] - truth[f].pose[Joint::LWrist]).norm();
  };
  // Back within 15 frames of the return, and held from there to the end.
  int back_at = -1;
  for (int f = kHiddenTo; f < kHiddenTo + kBack && back_at < 0; ++f)
    if (wristOff(f) < 0.08) back_at = f;
  CAPTURE(back_at, wristOff(kHiddenTo), wristOff(kHiddenTo + kBack));
  CHECK(back_at >= 0);
  double late = 0;
  for (int f = kHiddenTo + kBack; f < 120; ++f) late += wristOff(f);
  late /= 120 - kHiddenTo - kBack;
  CAPTURE(late);
  CHECK(late < 0.08);
}

TEST_CASE("a camera dark for 30 frames is left out, and tracking stays on",
          "[track_sequence][faults]") {
  const CleanRun& clean = cleanRun();
  test::TempDir dir;
  makeWalk(dir.file("ds"));
  const Rig rig = rigPreset("he4");
  const Camera& cam = rig.cameras[1];
  for (int f = 30; f < 60; ++f)
    cv::imwrite(dir.file("ds/" + cam.name + "/silhouette/" + frameFileName(f)),
                cv::Mat::zeros(cam.height, cam.width, CV_8UC1));
  const std::vector<double> e = runTrack(dir.file("ds"), dir.file("out"));
  int missing = 0;
  const double during = meanOver(e, 30, 60, &missing);
  CHECK(missing == 0);  // three cameras still carve the subject
  const double clean_during = meanOver(clean.error_mm, 30, 60, &missing);
  CAPTURE(during, clean_during);
  CHECK(during < clean_during + 40);
  // Within 30 frames of the camera's return, the errors are back to the clean run's.
  const double after = meanOver(e, 90, 120, &missing),
               clean_after = meanOver(clean.error_mm, 90, 120, &missing);
  CAPTURE(after, clean_after);
  CHECK(missing == 0);
  CHECK(after < clean_after + 15);
}

TEST_CASE("after 10 frames of heavily corrupted silhouettes tracking recovers within 30 frames",
          "[track_sequence][faults]") {
  const CleanRun& clean = cleanRun();
  test::TempDir dir;
  makeWalk(dir.file("ds"));
  const Rig rig = rigPreset("he4");
  cv::RNG rng(7);
  for (int f = 30; f < 40; ++f)
    for (const Camera& cam : rig.cameras) {
      const std::string path = dir.file("ds/" + cam.name + "/silhouette/" + frameFileName(f));
      cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
      // The lower half of the person lost, and large false blobs around it.
      const cv::Rect box = cv::boundingRect(m);
      m(cv::Rect(box.x, box.y + box.height / 2, box.width, box.height - box.height / 2)).setTo(0);
      for (int k = 0; k < 4; ++k)
        cv::circle(m, {rng.uniform(0, m.cols), rng.uniform(0, m.rows)}, rng.uniform(20, 60),
                   cv::Scalar(255), cv::FILLED);
      cv::imwrite(path, m);
    }
  const std::vector<double> e = runTrack(dir.file("ds"), dir.file("out"));
  // Only the corrupted frames are lost (skipped as input faults: empty rows).
  for (int f = 0; f < 120; ++f) {
    CAPTURE(f);
    CHECK(std::isnan(e[f]) == (f >= 30 && f < 40));
  }
  // Within 30 frames of the last corrupted one the errors are within 5 mm of the clean walk's
  // (tracked from frame 0, the same subject model). Which frame's state tracking restarts from
  // moves the settled error by a few mm either way: session 5, 34.0 against 31.5 (and 34.6 for the
  // clean walk initialised on frame 40); session 6, with the silhouette term, 34.2 against 31.9
  // (31.9 from frame 40), the extra error mostly in the knees (58/66 mm against the clean walk's
  // 52/60).
  int missing = 0;
  const double after = meanOver(e, 70, 120, &missing),
               clean_after = meanOver(clean.error_mm, 70, 120, &missing);
  CAPTURE(after, clean_after, missing);
  CHECK(missing == 0);
  CHECK(after < clean_after + 5);
  // ... and no frame between is far off.
  for (int f = 40; f < 70; ++f) {
    CAPTURE(f, e[f], clean.error_mm[f]);
    CHECK(e[f] < clean.error_mm[f] + 40);
  }
}

namespace {

// The frames of the track stage's re-initialisation attempts in a run, and of those not kept (the
// initialiser refused, or the tracked pose explained the voxels better), read from its log.
struct Attempts {
  std::vector<int> all, not_kept;
};

using test::CapturedLog;

Attempts reinitAttempts(const std::string& dataset, const std::string& out,
                        const std::vector<Override>& overrides) {
  std::string log;
  {
    const CapturedLog captured;
    Pipeline p =
        Pipeline::load(test::sourceDir() + "/pipelines/track.yaml", builtinStages(), overrides);
    RunOptions run;
    run.out_dir = out;
    run.progress = false;
    runPipeline(p, Dataset::open(dataset), run);
    log = captured.text();
  }
  Attempts a;
  std::istringstream lines(log);
  const std::regex frame_re("track.hierarchical: frame ([0-9]+): (.*)");
  std::smatch m;
  for (std::string line; std::getline(lines, line);) {
    if (!std::regex_search(line, m, frame_re)) continue;
    const int f = std::stoi(m[1]);
    const std::string what = m[2];
    if (what.find(", re-initialising") != std::string::npos) a.all.push_back(f);
    if (what.find("re-initialisation failed") != std::string::npos ||
        what.find("kept the tracked pose") != std::string::npos)
      a.not_kept.push_back(f);
  }
  return a;
}

}  // namespace

TEST_CASE("after a re-initialisation that is not kept, the next attempt waits reinit_retry_frames",
          "[track_sequence]") {
  test::TempDir dir;
  makeDataset(dir.file("ds"), "builtin:balance", 40);
  // A fitness threshold no tracked frame reaches: every frame asks for a re-initialisation.
  const Override always{"track.hierarchical", "reinit_fitness", "0.99"};
  const Attempts eager =
      reinitAttempts(dir.file("ds"), dir.file("eager"),
                     {always, {"track.hierarchical", "reinit_retry_frames", "0"}});
  // Without the wait, attempts follow a refused one on the next frame.
  REQUIRE_FALSE(eager.not_kept.empty());
  int next_frame = 0;
  for (int f : eager.not_kept) next_frame += std::count(eager.all.begin(), eager.all.end(), f + 1);
  CHECK(next_frame > 0);

  const Attempts patient =
      reinitAttempts(dir.file("ds"), dir.file("patient"),
                     {always, {"track.hierarchical", "reinit_retry_frames", "5"}});
  REQUIRE_FALSE(patient.not_kept.empty());
  CHECK(patient.all.size() < eager.all.size());
  for (int f : patient.not_kept) {
    CAPTURE(f);
    const auto later = std::upper_bound(patient.all.begin(), patient.all.end(), f);
    if (later != patient.all.end()) CHECK(*later >= f + 6);  // frames f+1 .. f+5 make no attempt
  }
}

TEST_CASE("a re-initialisation whose fitted pose does not stand is refused and tracking goes on",
          "[track_sequence]") {
  // Tracking starts with legs a third of their length; a re-initialisation keeps the subject's bone
  // lengths, so at walking frame 24 (one the initialiser accepts, init_test.cpp) its fitted pose
  // has no foot near the floor: the stage refuses it, as init.silhouette does, and goes on
  // tracking.
  const test::RenderedFrames capture(rigPreset("he4"));
  auto stage = builtinStages().create("track.hierarchical");
  stage->options().set("reinit_fitness", "0.99");  // every tracked frame asks for one
  stage->initialize(capture.context());

  const auto walk = builtinMotion("walk", 60, 60);
  Skeleton short_legs = walk.frames[21];
  for (const LimbChain& leg : {kLimbChains[2], kLimbChains[3]}) {
    const Skeleton& t = walk.frames[21];
    short_legs.set(leg.b, t[leg.a] + (t[leg.b] - t[leg.a]) / 3);
    short_legs.set(leg.c, short_legs[leg.b] + (t[leg.c] - t[leg.b]) / 3);
  }
  PosePayload first;
  first.frame = 21;
  first.pose = short_legs;
  first.model = BodyModel::fromSkeleton(short_legs);
  first.reinitialised = true;
  FrameContext at21 = capture.frame(walk.frames[21], 21);
  stage->process(first, at21);

  PosePayload next;
  next.frame = 24;
  FrameContext at24 = capture.frame(walk.frames[24], 24);
  const CapturedLog log;
  const Payload out = stage->process(next, at24);
  CAPTURE(log.text());
  CHECK_THAT(log.text(), Catch::Contains("frame 24: re-initialisation refused: foot_on_floor:"));
  const PosePayload& tracked = std::get<PosePayload>(out);
  CHECK_FALSE(tracked.pose.empty());
  CHECK_FALSE(tracked.reinitialised);
}

TEST_CASE("a run gives the same poses on one thread and on two", "[track_sequence]") {
  // --threads spreads the fit's starts, the subject model's probes and the detection start's
  // hypotheses over threads, and the runner reads the next frame's masks ahead; each writes only
  // its own result, so the poses are the same.
  test::TempDir dir;
  makeDataset(dir.file("ds"), "builtin:jog", 40);
  auto run = [&](int threads, const std::string& out) {
    const ThreadLimit limit(threads);
    CHECK(threadsAllowed() == threads);
    Pipeline p = Pipeline::load(test::sourceDir() + "/pipelines/track.yaml", builtinStages());
    RunOptions o;
    o.out_dir = dir.file(out);
    o.progress = false;
    runPipeline(p, Dataset::open(dir.file("ds")), o);
    std::ifstream in(dir.file(out + "/joints.csv"));
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string one = run(1, "one"), two = run(2, "two");
  CHECK(threadsAllowed() == 1);
  const auto rows = readJointsCsv(dir.file("one/joints.csv"));
  REQUIRE(rows.size() == 40);
  CHECK_FALSE(rows[39].pose.empty());
  CHECK(one == two);
}

TEST_CASE("a body tracked turned about its own axis turns back sooner where its knees bend",
          "[track_sequence]") {
  // The procedural body's walk, carved through four cameras, and the tracker started on its first
  // frame turned 30 degrees about the torso's axis. The model's torso is round: only the torso's
  // flattened outline and the legs' hips, a few centimetres off, tell the turn, and slowly. The
  // knees, bending in the hips' forward plane, tell it more.
  const Motion motion = builtinMotion("walk", 40, 60);
  const Skeleton& first = motion.frames[0];
  const Skeleton start =
      test::turnedAbout(first, (first[Joint::Neck] - first[Joint::Pelvis]).normalized(), 30.0);
  const test::CarvedBody capture(rigPreset("he4"));
  // The hips' line against the truth's, degrees about the vertical, after five frames.
  auto hipsOff = [](const Skeleton& s, const Skeleton& truth) {
    Eigen::Vector3d a = s[Joint::LHip] - s[Joint::RHip],
                    b = truth[Joint::LHip] - truth[Joint::RHip];
    a.z() = b.z() = 0;
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
  };
  auto track = [&](double knee_plane_weight) {
    TrackerOptions o;
    o.articulated.knee_plane_weight = knee_plane_weight;
    HierarchicalTracker tracker(o);
    tracker.reset(start, BodyModel::fromSkeleton(first));
    constexpr int kFrames = 5;
    for (int f = 1; f <= kFrames; ++f) {
      const LabelledCloud cloud = capture.carve(motion.frames[f]);
      REQUIRE(tracker.track(cloud, test::gridOf(cloud)).ok);
    }
    return hipsOff(tracker.pose(), motion.frames[kFrames]);
  };
  const double kept = track(0.0), turned_back = track(0.01);
  CAPTURE(kept, turned_back);
  CHECK(kept > 8);
  CHECK(turned_back < 5);
}

TEST_CASE("arms tracked folded up come back down with the hanging start", "[track_sequence]") {
  // The procedural body standing with its arms hanging against its sides, carved through four
  // cameras: the hull joins them to the trunk, so the detection finds no hands to seed them. The
  // tracker starts with both forearms folded up beside the upper arms. The other starts keep them
  // there; the hanging start gives the fit the arms' own place.
  const Skeleton truth = test::armsAtSides(builtinMotion("combo", 120, 60).frames[0], 4);
  const Eigen::Vector3d up = (truth[Joint::Neck] - truth[Joint::Pelvis]).normalized();
  Skeleton folded = truth;
  for (const auto& [elbow, wrist] : {std::make_pair(Joint::LElbow, Joint::LWrist),
                                     std::make_pair(Joint::RElbow, Joint::RWrist)}) {
    const Eigen::Vector3d forward = torsoForward(truth);
    folded.set(wrist, folded[elbow] + truth.boneLength(wrist) * (up + 0.4 * forward).normalized());
  }
  const Rig rig = rigPreset("he4");
  const test::CarvedBody capture(rig);
  const LabelledCloud cloud = capture.carve(truth);
  const std::vector<Ray> rays = silhouetteRays(rig.cameras, capture.silhouettes(truth));
  auto wristsOff = [&](bool hanging_start) {
    TrackerOptions o;
    o.hanging_start = hanging_start;
    HierarchicalTracker tracker(o);
    tracker.reset(folded, BodyModel::fromSkeleton(truth));
    for (int f = 0; f < 3; ++f) REQUIRE(tracker.track(cloud, test::gridOf(cloud), rays).ok);
    const Skeleton& s = tracker.pose();
    return std::max((s[Joint::LWrist] - truth[Joint::LWrist]).norm(),
                    (s[Joint::RWrist] - truth[Joint::RWrist]).norm());
  };
  const double without = wristsOff(false), with = wristsOff(true);
  CAPTURE(without, with);
  CHECK(without > 0.2);
  CHECK(with < 0.08);
}

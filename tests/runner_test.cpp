#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "builtin_stages.h"
#include "scene.h"
#include "voxcap/core/error.h"
#include "voxcap/core/parallel.h"
#include "voxcap/io/joints_csv.h"
#include "voxcap/pipeline/runner.h"

using namespace voxcap;
namespace fs = std::filesystem;

namespace {

// Gives a pose whose pelvis x is the number of cameras with a mask; fails on frame 2.
class CountingPose : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::SilhouetteSet; }
  PayloadType outputType() const override { return PayloadType::Pose; }

 protected:
  Payload run(const Payload& in, FrameContext& frame) override {
    const auto& s = std::get<SilhouetteSet>(in);
    if (s.frame == 2) throw Error("synthetic failure");
    REQUIRE(frame.has(PayloadType::SilhouetteSet));  // earlier payloads are visible to later stages
    PosePayload p;
    p.frame = s.frame;
    p.pose.set(Joint::Pelvis,
               {static_cast<double>(s.available()), static_cast<double>(s.frame), 0.0});
    return p;
  }
};

StageRegistry testRegistry() {
  StageRegistry r;
  r.add("silhouette.load", "", [] { return builtinStages().create("silhouette.load"); });
  r.add<CountingPose>("test.pose", "");
  return r;
}

std::shared_ptr<Dataset> fixture(const test::TempDir& dir) {
  Rig rig = test::ringRig(3, 4.0, 2.0, 96, 72);
  test::Scene scene{std::make_shared<test::Sphere>(Eigen::Vector3d(0, 0, 1), 0.4)};
  std::vector<std::vector<cv::Mat>> masks(5);
  for (auto& f : masks)
    for (const Camera& cam : rig.cameras) f.push_back(test::renderMask(cam, scene));
  masks[1][0] = cv::Mat();  // C1 drops frame 1
  test::writeDataset(dir.file("ds"), rig, masks);
  return Dataset::open(dir.file("ds"));
}

}  // namespace

TEST_CASE("the runner streams poses, skips a failed frame and writes run.json", "[runner]") {
  test::TempDir dir;
  auto ds = fixture(dir);
  Pipeline p = Pipeline::parse("- type: silhouette.load\n  dump: true\n- type: test.pose\n",
                               "p.yaml", testRegistry());
  RunOptions opt;
  opt.out_dir = dir.file("out");
  opt.progress = false;
  opt.sinks = builtinSinks();
  const RunSummary s = runPipeline(p, ds, opt);
  CHECK(s.frames_total == 5);
  CHECK(s.frames_failed == 1);
  CHECK(s.camera_frames_missing == 1);
  REQUIRE(s.failures.size() == 1);
  CHECK_THAT(s.failures[0], Catch::Contains("frame 2: stage test.pose: synthetic failure"));

  const auto rows = readJointsCsv(dir.file("out/joints.csv"));
  REQUIRE(rows.size() == 5);
  CHECK(rows[0].pose[Joint::Pelvis].x() == 3);
  CHECK(rows[1].pose[Joint::Pelvis].x() == 2);  // the dropped camera is left out, the frame goes on
  CHECK(rows[2].pose.empty());                  // the failed frame is an empty row
  CHECK(rows[4].pose[Joint::Pelvis].y() == 4);

  // Exports: TRC and JSON of every frame; no BVH, as no frame has a whole skeleton (a warning says
  // so).
  CHECK(fs::exists(dir.file("out/poses.trc")));
  CHECK_FALSE(fs::exists(dir.file("out/poses.bvh")));
  CHECK(s.outputs.size() == 3);  // and stage_ms.png
  const cv::Mat timing = cv::imread(dir.file("out/stage_ms.png"));
  CHECK(timing.cols == 900);  // the timing plot of run.json
  std::ifstream pj(dir.file("out/poses.json"));
  const nlohmann::json poses = nlohmann::json::parse(pj);
  REQUIRE(poses["frames"].size() == 5);
  CHECK(poses["frames"][2]["joints"]["pelvis"].is_null());
  CHECK(poses["frames"][4]["joints"]["pelvis"][1] == 4.0);

  std::ifstream in(dir.file("out/run.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["frames"]["failed"] == 1);
  CHECK(j["camera_frames_missing"] == 1);
  REQUIRE(j["stages"].size() == 2);
  CHECK(j["stages"][0]["type"] == "silhouette.load");
  CHECK(j["stages"][0]["frames_processed"] == 5);
  CHECK(j["stages"][1]["frames_processed"] == 4);
  CHECK(j["stages"][1]["frames_failed"] == 1);
  CHECK(j["stages"][0]["max_ms"].get<double>() >= j["stages"][0]["mean_ms"].get<double>());
  CHECK(j["fps_end_to_end"].get<double>() > 0);

  // Dumps: a PNG per camera and frame for the stage with dump: true, only for present cameras.
  const cv::Mat dumped =
      cv::imread(dir.file("out/dumps/silhouette.load/000000_cam0.png"), cv::IMREAD_UNCHANGED);
  REQUIRE_FALSE(dumped.empty());
  CHECK(cv::countNonZero(dumped) == cv::countNonZero(ds->frame(0).silhouette(0)));
  CHECK_FALSE(fs::exists(dir.file("out/dumps/silhouette.load/000001_cam0.png")));
  CHECK(fs::exists(dir.file("out/dumps/silhouette.load/000001_cam1.png")));
  CHECK_FALSE(fs::exists(dir.file("out/dumps/test.pose")));
}

TEST_CASE("with two threads the next frame's files are read ahead, with the same outcome",
          "[runner]") {
  test::TempDir dir;
  auto ds = fixture(dir);
  // A corrupt mask as well as the dropped one: both are reported on their own frame either way.
  std::ofstream(dir.file("ds/C2/silhouette/000003.png")) << "not a png";
  auto run = [&](int threads, const std::string& out) {
    const ThreadLimit limit(threads);
    Pipeline p =
        Pipeline::parse("- type: silhouette.load\n- type: test.pose\n", "p.yaml", testRegistry());
    RunOptions opt;
    opt.out_dir = dir.file(out);
    opt.progress = false;
    return runPipeline(p, Dataset::open(dir.file("ds")), opt);
  };
  const RunSummary one = run(1, "one"), two = run(2, "two");
  CHECK(one.camera_frames_missing == 2);
  CHECK(two.camera_frames_missing == 2);
  CHECK(two.frames_failed == one.frames_failed);
  const auto a = readJointsCsv(dir.file("one/joints.csv")),
             b = readJointsCsv(dir.file("two/joints.csv"));
  REQUIRE(a.size() == 5);
  REQUIRE(b.size() == 5);
  CHECK(b[1].pose[Joint::Pelvis].x() == 2);  // frame 1 without C1
  CHECK(b[3].pose[Joint::Pelvis].x() == 2);  // frame 3 without the corrupt C2 mask
  for (int f : {0, 1, 3, 4}) CHECK(a[f].pose[Joint::Pelvis] == b[f].pose[Joint::Pelvis]);
}

namespace {

// A first stage that records which frames were read ahead, and whether before their turn.
std::mutex g_ahead_mutex;
std::set<int> g_read_ahead, g_ahead_of_turn;

class ReadAhead : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::FrameSet; }
  PayloadType outputType() const override { return PayloadType::SilhouetteSet; }

 protected:
  void prefetchInput(const FrameSet& frames) const override {
    const std::lock_guard<std::mutex> lock(g_ahead_mutex);
    g_read_ahead.insert(frames.frame());
  }
  Payload run(const Payload& in, FrameContext&) override {
    const FrameSet& frames = std::get<FrameSet>(in);
    {
      const std::lock_guard<std::mutex> lock(g_ahead_mutex);
      if (g_read_ahead.count(frames.frame())) g_ahead_of_turn.insert(frames.frame());
    }
    SilhouetteSet out;
    out.frame = frames.frame();
    out.masks.resize(frames.cameraCount());
    return out;
  }
};

}  // namespace

TEST_CASE("the runner asks the first stage to read each next frame ahead only with threads",
          "[runner]") {
  test::TempDir dir;
  auto ds = fixture(dir);
  StageRegistry r;
  r.add<ReadAhead>("test.ahead", "");
  for (int threads : {1, 2}) {
    g_read_ahead.clear();
    g_ahead_of_turn.clear();
    const ThreadLimit limit(threads);
    Pipeline p = Pipeline::parse("- type: test.ahead\n", "p.yaml", r);
    RunOptions opt;
    opt.out_dir = dir.file("out" + std::to_string(threads));
    opt.progress = false;
    runPipeline(p, ds, opt);
    INFO(threads << " threads");
    // Frames 1-4 are each read ahead while the one before runs, and always before their turn;
    // frame 0 is nobody's next.
    CHECK(g_read_ahead == (threads == 1 ? std::set<int>{} : std::set<int>{1, 2, 3, 4}));
    CHECK(g_ahead_of_turn == g_read_ahead);
  }
}

TEST_CASE("a frame range runs only those frames", "[runner]") {
  test::TempDir dir;
  auto ds = fixture(dir);
  Pipeline p =
      Pipeline::parse("- type: silhouette.load\n- type: test.pose\n", "p.yaml", testRegistry());
  RunOptions opt;
  opt.out_dir = dir.file("out");
  opt.progress = false;
  parseFrameRange("3:5", opt.first_frame, opt.end_frame);
  const RunSummary s = runPipeline(p, ds, opt);
  CHECK(s.frames_total == 2);
  const auto rows = readJointsCsv(dir.file("out/joints.csv"));
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].frame == 3);
  int a, b;
  CHECK_THROWS_WITH(parseFrameRange("5:3", a, b), Catch::Contains("empty"));
  CHECK_THROWS_WITH(parseFrameRange("x", a, b), Catch::Contains("expected A:B"));
  parseFrameRange("7:", a, b);
  CHECK(a == 7);
  CHECK(b == -1);
}

TEST_CASE("too few cameras fail the frame in silhouette.load", "[runner]") {
  test::TempDir dir;
  auto ds = fixture(dir);
  Pipeline p = Pipeline::parse("- type: silhouette.load\n  min_cameras: 3\n- type: test.pose\n",
                               "p.yaml", testRegistry());
  RunOptions opt;
  opt.out_dir = dir.file("out");
  opt.progress = false;
  const RunSummary s = runPipeline(p, ds, opt);
  CHECK(s.stages[0].frames_failed == 1);
  CHECK_THAT(s.failures[0], Catch::Contains("frame 1: stage silhouette.load: only 2 of 3 cameras"));
}

namespace {

// A sink of its own format: the frames with a pose, one line each; and one that always fails.
class FramesSink : public RunSink {
 public:
  std::string file() const override { return "frames.txt"; }
  bool wants(const RunSummary& s) const override { return !s.joints_csv.empty(); }
  void write(const std::string& path, const RunSummary& s) const override {
    std::ofstream out(path);
    for (const PoseRecord& r : s.poses.frames)
      if (!r.pose.empty()) out << r.frame << "\n";
  }
};
class BrokenSink : public RunSink {
 public:
  std::string file() const override { return "broken.bin"; }
  void write(const std::string&, const RunSummary&) const override { throw Error("disk full"); }
};

}  // namespace

TEST_CASE("run sinks write their files from the finished run; a failed one loses nothing else",
          "[runner]") {
  test::TempDir dir;
  auto ds = fixture(dir);
  RunOptions opt;
  opt.out_dir = dir.file("out");
  opt.progress = false;
  opt.sinks = {std::make_shared<BrokenSink>(), std::make_shared<FramesSink>()};
  Pipeline p =
      Pipeline::parse("- type: silhouette.load\n- type: test.pose\n", "p.yaml", testRegistry());
  const RunSummary s = runPipeline(p, ds, opt);
  REQUIRE(s.outputs.size() == 1);
  CHECK(s.outputs[0] == dir.file("out/frames.txt"));
  std::ifstream in(dir.file("out/frames.txt"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text == "0\n1\n3\n4\n");  // frame 2 failed in its stage
  CHECK(fs::exists(dir.file("out/joints.csv")));
  CHECK_FALSE(fs::exists(dir.file("out/broken.bin")));
  // A pipeline without a pose: the pose sink is not asked.
  RunOptions masks_only = opt;
  masks_only.out_dir = dir.file("masks");
  Pipeline q = Pipeline::parse("- type: silhouette.load\n", "q.yaml", testRegistry());
  CHECK(runPipeline(q, ds, masks_only).outputs.empty());
  CHECK_FALSE(fs::exists(dir.file("masks/frames.txt")));
}

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <set>
#include <tuple>
#include <opencv2/imgproc.hpp>

#include "builtin_stages.h"
#include "carved_body.h"
#include "scene.h"
#include "voxcap/eval/pose_error.h"
#include "voxcap/init/body_fit.h"
#include "voxcap/init/init_checks.h"
#include "voxcap/init/initializer.h"
#include "voxcap/init/template_init.h"
#include "voxcap/init/region_model.h"
#include "voxcap/init/skeleton2d.h"
#include "voxcap/io/dataset.h"
#include "voxcap/io/joints_csv.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/synth/generator.h"
#include "voxcap/synth/procedural_body.h"
#include "voxcap/synth/renderer.h"
#include "voxcap/synth/rig_presets.h"

using namespace voxcap;

namespace {

// The initialiser's options on the rig's carving grid at 2 cm, as carve.sfs would hand it.
InitOptions optionsFor(const Rig& rig) {
  InitOptions o;
  o.grid = VoxelGrid(captureVolume(rig), 0.02);
  return o;
}

// A neutral standing subject facing the camera (facing -Y towards a camera on -Y).
// `change`, if given, alters the pose before it is rendered.
struct FrontView {
  Camera camera = Camera::lookAt("F", {0, -3.5, 1.0}, {0, 0, 0.95}, 600, 480, 640);
  Skeleton pose;
  cv::Mat mask, labels;
  explicit FrontView(const std::function<void(Skeleton&)>& change = {}) {
    pose = builtinMotion("balance", 1, 60).frames[0];  // the neutral first frame
    // Turn the subject to face -Y (the motion starts facing +X at (0, -1)): rotate about Z,
    // recentre.
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d c = pose[Joint::Pelvis];
    for (int j = 0; j < kNumJoints; ++j) {
      pose.position[j] = R * (pose.position[j] - c) + Eigen::Vector3d(0, 0, c.z());
    }
    if (change) change(pose);
    BodyRenderer(camera).render(proceduralBody(pose, BodyBuild{}), mask, &labels);
  }
  Eigen::Vector2d px(Joint j) const { return *camera.project(pose[j]); }
};

// `joints` turned by `degrees` about the axis `axis` through joint `pivot`.
void turn(Skeleton& pose, Joint pivot, std::initializer_list<Joint> joints,
          const Eigen::Vector3d& axis, double degrees) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(degrees * M_PI / 180, axis.normalized()).toRotationMatrix();
  for (Joint j : joints) pose.set(j, pose[pivot] + R * (pose[j] - pose[pivot]));
}

// Each voxel labelled with the generator's part nearest to it (the truth's cylinders).
void labelByNearestPart(LabelledCloud& cloud, const Skeleton& truth) {
  const auto solids = BodyModel::fromSkeleton(truth).solids(truth);
  for (VoxelPoint& v : cloud) {
    const Eigen::Vector3d x(v.x, v.y, v.z);
    int best = 0;
    for (int p = 1; p < kNumParts; ++p)
      if (solids[p].distance(x) < solids[best].distance(x)) best = p;
    v.label = static_cast<std::uint32_t>(idx(partAt(best)));
  }
}

// `body`'s silhouette in every camera of `rig`.
SilhouetteSet renderedSilhouettes(const Rig& rig, const std::vector<Ellipsoid>& body) {
  SilhouetteSet sil;
  for (const Camera& cam : rig.cameras) {
    cv::Mat m;
    BodyRenderer(cam).render(body, m);
    sil.masks.push_back(m);
  }
  return sil;
}

// The procedural body at `pose`, its silhouette in every camera of `rig`.
SilhouetteSet renderedSilhouettes(const Rig& rig, const Skeleton& pose) {
  return renderedSilhouettes(rig, proceduralBody(pose, BodyBuild{}));
}

// `start` fitted to the 2 cm voxels `cloud` with `options`, its body model made from it.
Skeleton fittedBody(const LabelledCloud& cloud, const Skeleton& start,
                    const BodyFitOptions& options) {
  BodyModel model = BodyModel::fromSkeleton(start);
  Skeleton pose = start;
  REQUIRE(fitBodyToVoxels(cloud, test::gridOf(cloud), pose, model, options));
  return pose;
}

// A clip of ../shared/data/mocap (`clip`: its path there) rendered into `dir` as the benchmarks
// render it: the procedural body, the he4 rig, 120 frames (the clip is centred on that whole path).
std::shared_ptr<Dataset> renderedClip(const test::TempDir& dir, const std::string& clip) {
  SynthOptions synth;
  synth.motion = test::sharedDir() + "/data/mocap/" + clip;
  synth.frames = 120;
  synth.out = dir.file("clip");
  generateDataset(synth);
  return Dataset::open(synth.out);
}

// A dataset frame's silhouettes, every camera's.
std::vector<cv::Mat> masksOf(const FrameSet& frame) {
  std::vector<cv::Mat> masks;
  for (int c = 0; c < frame.cameraCount(); ++c) masks.push_back(frame.silhouette(c));
  return masks;
}

// The subject's facing direction from the truth: the left is up x forward.
Eigen::Vector3d truthFacing(const Skeleton& truth) {
  Eigen::Vector3d left = truth[Joint::LShoulder] - truth[Joint::RShoulder];
  left.z() = 0;
  return left.cross(Eigen::Vector3d::UnitZ()).normalized();
}

// Two lower legs standing on the floor, labelled left and right shin: a column of 2 cm voxels
// 0.45 m high around each of `ankles`, and a foot from each along its `toes` direction.
LabelledCloud twoShins(const Eigen::Vector2d ankles[2], const Eigen::Vector2d toes[2]) {
  LabelledCloud cloud;
  auto add = [&](const Eigen::Vector3d& p, BodyPart part) {
    VoxelPoint v;
    v.x = static_cast<float>(p.x()), v.y = static_cast<float>(p.y()),
    v.z = static_cast<float>(p.z());
    v.label = static_cast<std::uint32_t>(idx(part));
    cloud.push_back(v);
  };
  for (int leg = 0; leg < 2; ++leg) {
    const BodyPart part = leg == 0 ? BodyPart::LLowerLeg : BodyPart::RLowerLeg;
    const Eigen::Vector2d toe = toes[leg].normalized(), side(-toe.y(), toe.x());
    for (double z = 0.01; z < 0.45; z += 0.02)
      for (double a = -0.04; a <= 0.04; a += 0.02)
        for (double b = -0.04; b <= 0.04; b += 0.02)
          add(Eigen::Vector3d(ankles[leg].x() + a, ankles[leg].y() + b, z), part);
    for (double along = 0.06; along <= 0.20; along += 0.02)
      for (double across = -0.04; across <= 0.04; across += 0.02) {
        const Eigen::Vector2d p = ankles[leg] + along * toe + across * side;
        add(Eigen::Vector3d(p.x(), p.y(), 0.01), part);
      }
  }
  return cloud;
}

// Two standing feet on the 2 cm grid (centres at odd centimetres, as the carver writes them), every
// voxel labelled torso: around each of `ankles` a shin column 0.45 m high and 8 cm across, and a
// foot 4 cm high from 4 cm behind the ankle to 20 cm ahead along `toes`, 8 cm wide.
LabelledCloud standingFeet(const Eigen::Vector2d ankles[2], const Eigen::Vector2d toes[2]) {
  LabelledCloud cloud;
  for (int i = -40; i < 40; ++i)
    for (int j = -40; j < 40; ++j)
      for (int k = 0; k < 23; ++k) {
        const Eigen::Vector3d p(0.02 * i + 0.01, 0.02 * j + 0.01, 0.02 * k + 0.01);
        bool inside = false;
        for (int leg = 0; leg < 2; ++leg) {
          const Eigen::Vector2d d = p.head<2>() - ankles[leg], toe = toes[leg].normalized();
          const double along = d.dot(toe), across = std::abs(d.x() * toe.y() - d.y() * toe.x());
          inside = inside || d.norm() <= 0.04 ||
                   (p.z() < 0.04 && along >= -0.04 && along <= 0.20 && across <= 0.04);
        }
        if (!inside) continue;
        VoxelPoint v(static_cast<float>(p.x()), static_cast<float>(p.y()),
                     static_cast<float>(p.z()));
        v.label = static_cast<std::uint32_t>(idx(BodyPart::Torso));
        cloud.push_back(v);
      }
  return cloud;
}

}  // namespace

TEST_CASE("feetPointing follows the soles' long axes away from the shins, labels aside", "[init]") {
  const Eigen::Vector2d apart[2] = {{0.0, 0.12}, {0.0, -0.12}};
  const double turn = 30 * M_PI / 180;
  const Eigen::Vector2d turned(std::cos(turn), std::sin(turn));
  const Eigen::Vector2d both[2] = {turned, turned};
  const auto pointing =
      feetPointing(standingFeet(apart, both), test::gridOf(standingFeet(apart, both)), 1.75);
  REQUIRE(pointing);
  CHECK(pointing->head<2>().dot(turned) > std::cos(3 * M_PI / 180));
  CHECK(pointing->z() == 0.0);
  // A phantom island ahead of the feet, larger than either, with no shin above it is passed over.
  LabelledCloud with_phantom = standingFeet(apart, both);
  for (int i = 14; i < 28; ++i)
    for (int j = -7; j < 7; ++j)
      for (int k = 0; k < 2; ++k)
        with_phantom.push_back(VoxelPoint(0.02f * i + 0.01f, 0.02f * j + 0.01f, 0.02f * k + 0.01f));
  const auto past_phantom = feetPointing(with_phantom, test::gridOf(with_phantom), 1.75);
  REQUIRE(past_phantom);
  CHECK(past_phantom->head<2>().dot(turned) > std::cos(3 * M_PI / 180));
  // A foot on its toes (its sole's island round, under the shin) has no axis: the other tells
  // alone.
  auto nearAnkle = [&](const VoxelPoint& v, int leg) {
    return std::hypot(v.x - apart[leg].x(), v.y - apart[leg].y()) <= 0.041;
  };
  LabelledCloud on_toes;
  for (const VoxelPoint& v : standingFeet(apart, both))
    if (nearAnkle(v, 1) || std::hypot(v.x - apart[0].x(), v.y - apart[0].y()) < 0.2)
      on_toes.push_back(v);
  const auto one_foot = feetPointing(on_toes, test::gridOf(on_toes), 1.75);
  REQUIRE(one_foot);
  CHECK(one_foot->head<2>().dot(turned) >
        std::cos(6 * M_PI / 180));  // one rasterised foot: 5 degrees
  // A heel raised: the shin ends 9 cm up and the sole's island is the toes, a band across the foot
  // (5 voxels across, 3 along: its long axis 90 degrees from the foot's). The flat foot, longer for
  // its width, weighs more; the two alike would give 45 degrees.
  LabelledCloud heel_raised;
  for (const VoxelPoint& v : standingFeet(apart, both))
    if (v.y > 0 || (nearAnkle(v, 1) && v.z > 0.09f))
      heel_raised.push_back(v);  // leg 0 whole (y > 0), leg 1's shin
  const Eigen::Vector2d side(-turned.y(), turned.x());
  for (int i = -20; i < 20; ++i)
    for (int j = -20; j < 20; ++j) {
      const Eigen::Vector2d d = Eigen::Vector2d(0.02 * i + 0.01, 0.02 * j + 0.01) - apart[1];
      if (d.dot(turned) > 0.05 && d.dot(turned) < 0.11 && std::abs(d.dot(side)) < 0.05)
        heel_raised.push_back(VoxelPoint(0.02f * i + 0.01f, 0.02f * j + 0.01f, 0.01f));
    }
  const auto flat_foot = feetPointing(heel_raised, test::gridOf(heel_raised), 1.75);
  REQUIRE(flat_foot);
  CHECK(flat_foot->head<2>().dot(turned) > std::cos(30 * M_PI / 180));
  // Feet pointing opposite ways tell nothing, and neither do shins without feet.
  const Eigen::Vector2d opposite[2] = {{1, 0}, {-1, 0}};
  CHECK_FALSE(feetPointing(standingFeet(apart, opposite),
                           test::gridOf(standingFeet(apart, opposite)), 1.75));
  LabelledCloud shins_only;
  for (const VoxelPoint& v : standingFeet(apart, both))
    if (nearAnkle(v, 0) || nearAnkle(v, 1)) shins_only.push_back(v);
  CHECK_FALSE(feetPointing(shins_only, test::gridOf(shins_only), 1.75));
}

TEST_CASE(
    "the left-right axis for the body fit runs across the feet, not where a reaching arm turns the "
    "chest",
    "[init]") {
  // Two frames of the built-in gestures rendered into he4, an arm reaching forwards through the
  // chest band: the chest's widest direction turns 23-26 degrees towards it (the MakeHuman
  // gestures' such frames were initialised 28 degrees round, at 81 mm); the feet's axis stays
  // within a degree.
  const Rig rig = rigPreset("he4");
  test::TempDir dir;
  const Initializer init(rig, optionsFor(rig), dir.path());
  const auto gestures = builtinMotion("gestures", 120, 60);
  auto degreesOff = [](const Eigen::Vector3d& axis, const Eigen::Vector3d& left) {
    return std::acos(std::min(1.0, std::abs(axis.dot(left)))) * 180 / M_PI;
  };
  for (int f : {62, 70}) {
    const Skeleton& truth = gestures.frames[f];
    const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(truthFacing(truth));
    const InitResult r = init.run(renderedSilhouettes(rig, truth));
    CAPTURE(f, r.reason);
    REQUIRE(r.ok);
    REQUIRE(r.across);
    CHECK(degreesOff(*r.across, left) < 3.0);
    const auto chest = chestAcross(*r.voxels, r.pose);
    REQUIRE(chest);
    CHECK(degreesOff(*chest, left) > 15.0);  // the axis the fit would square the torso to
  }
}

TEST_CASE("the body fit squares the torso across the feet however far the junctions turned it",
          "[init][shared]") {
  if (test::sharedDir().empty()) {
    WARN("skipped: ../shared/data is absent");
    return;
  }
  // CMU 12_03 (walking) frames 63 and 70, as scripts/bench_init.sh renders them: the junction
  // voxels' shoulder and hip line lies 56 and 67 degrees round, the feet's axis within 4 of the
  // truth. A fit that took an axis only within 45 degrees of the junctions' line would square these
  // frames to the junctions.
  test::TempDir dir;
  const auto walk = renderedClip(dir, "cmu_mbfriendly/12_03.bvh");
  const std::vector<PoseRow> truths = walk->truth();
  const Rig& rig = walk->rig();
  const Initializer init(rig, optionsFor(rig), dir.path());
  const test::CarvedBody carver(rig);
  auto degreesOff = [](Eigen::Vector3d axis, const Eigen::Vector3d& left) {
    axis.z() = 0;
    return std::acos(std::min(1.0, std::abs(axis.normalized().dot(left)))) * 180 / M_PI;
  };
  for (int f : {63, 70}) {
    REQUIRE(truths.at(f).frame == f);
    const Skeleton& truth = truths[f].pose;
    const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(truthFacing(truth));
    SilhouetteSet sil;
    sil.masks = masksOf(walk->frame(f));
    const InitResult r = init.run(sil);
    CAPTURE(f, r.reason);
    REQUIRE(r.ok);
    REQUIRE(r.across);
    CHECK(degreesOff(*r.across, left) < 10.0);
    const Eigen::Vector3d junctions = r.pose[Joint::LShoulder] - r.pose[Joint::RShoulder] +
                                      r.pose[Joint::LHip] - r.pose[Joint::RHip];
    REQUIRE(degreesOff(junctions, left) > 45.0);  // what makes this frame a test of the rule
    BodyFitOptions o;
    o.across = r.across;
    o.height = r.height;
    Skeleton fitted = r.pose;
    BodyModel model = r.model;
    const LabelledCloud carved = carver.carve(sil.masks);
    REQUIRE(fitBodyToVoxels(carved, test::gridOf(carved), fitted, model, o));
    const double turned = degreesOff(fitted[Joint::LShoulder] - fitted[Joint::RShoulder], left);
    CAPTURE(turned, poseErrorMm(truth, r.pose), poseErrorMm(truth, fitted));
    CHECK(turned < 12.0);
    // 12_03's torso is short and its neck long: the fit takes the lowered neck (kNeckDrops in
    // body_fit.cpp). Measured: 3.1 and 4.5 cm off.
    const double neck_off = (fitted[Joint::Neck] - truth[Joint::Neck]).norm();
    CAPTURE(neck_off);
    CHECK(neck_off < 0.06);
  }
}

TEST_CASE("Step 1: DT, torso PCA and the rectangle-constrained root on a rendered neutral pose",
          "[init]") {
  const FrontView v;
  // The subject's left is on the image right in a front view.
  REQUIRE(v.px(Joint::LShoulder).x() > v.px(Joint::RShoulder).x());
  const Skeleton2d s = extractSkeleton2d(v.mask);
  REQUIRE(s.ok);
  // v1 runs down the body: the image vertical within 5 degrees.
  CHECK(std::acos(std::fabs(s.v1.dot(Eigen::Vector2d(0, 1)))) * 180 / M_PI < 5.0);
  // The DT maximum lies inside the torso, between the shoulders and the pelvis.
  CHECK(s.p_dt_max.y() > v.px(Joint::Neck).y());
  CHECK(s.p_dt_max.y() < v.px(Joint::Pelvis).y());
  const double H = s.height_px;
  CHECK(H > 250);
  // Root and joints within a few percent of the body height of the projected truth.
  CAPTURE(H, s.root.transpose().eval(), v.px(Joint::Pelvis).transpose().eval());
  CHECK((s.root - v.px(Joint::Pelvis)).norm() < 0.03 * H);
  CHECK((s.neck - v.px(Joint::Neck)).norm() < 0.04 * H);
  CHECK((s.head - v.px(Joint::Head)).norm() < 0.04 * H);
  // Side 0 (image right) is the subject's left here.
  CHECK((s.shoulder[0] - v.px(Joint::LShoulder)).norm() < 0.04 * H);
  CHECK((s.hip[1] - v.px(Joint::RHip)).norm() < 0.04 * H);
  CHECK((s.wrist[0] - v.px(Joint::LWrist)).norm() < 0.05 * H);
  CHECK((s.knee[1] - v.px(Joint::RKnee)).norm() < 0.05 * H);
  CHECK((s.ankle[0] - v.px(Joint::LAnkle)).norm() < 0.05 * H);
}

TEST_CASE("Step 1 refuses a silhouette whose legs are together", "[init]") {
  cv::Mat blob = cv::Mat::zeros(400, 300, CV_8UC1);
  cv::ellipse(blob, {150, 200}, {50, 170}, 0, 0, 360, cv::Scalar(255), cv::FILLED);
  const Skeleton2d s = extractSkeleton2d(blob);
  CHECK_FALSE(s.ok);
  CHECK_FALSE(s.reason.empty());
}

TEST_CASE("Step 1 gives a leg stepping out sideways in the image to the leg, not to the arm",
          "[init]") {
  // The left leg swung 50 degrees out to the side (image right): below the root its pixels lie as
  // far from the torso axis as a hand held out. Until session 10 they went to the arm, whose
  // fingertip then came out at the foot.
  const FrontView v([](Skeleton& p) {
    turn(p, Joint::LHip, {Joint::LKnee, Joint::LAnkle}, {0, 1, 0}, -50);
  });
  REQUIRE(v.px(Joint::LAnkle).x() >
          v.px(Joint::LHip).x() + 80);  // the foot well out to the image right
  const Skeleton2d s = extractSkeleton2d(v.mask);
  REQUIRE(s.ok);
  const double H = s.height_px;
  CHECK((s.wrist[0] - v.px(Joint::LWrist)).norm() < 0.08 * H);
  CHECK((s.ankle[0] - v.px(Joint::LAnkle)).norm() < 0.08 * H);
}

TEST_CASE("Step 1 refuses legs that cross in the image, closing a hole below the crotch",
          "[init]") {
  // The neutral front view (legs apart, accepted) with the legs joined across at the knees, as a
  // walker's legs are where they cross seen at an angle: a hole between crotch and knees.
  FrontView v;
  REQUIRE(extractSkeleton2d(v.mask).ok);
  const Eigen::Vector2d l = v.px(Joint::LKnee), r = v.px(Joint::RKnee);
  cv::line(v.mask, cv::Point(static_cast<int>(r.x()), static_cast<int>(r.y())),
           cv::Point(static_cast<int>(l.x()), static_cast<int>(l.y())), cv::Scalar(255), 12);
  const Skeleton2d s = extractSkeleton2d(v.mask);
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.reason, Catch::Contains("legs cross"));
}

TEST_CASE("Step 2: Eqs. (2)-(3) label over 90% of pixels like the generator's parts", "[init]") {
  const FrontView v;
  const Skeleton2d s = extractSkeleton2d(v.mask);
  REQUIRE(s.ok);
  const cv::Mat labels = classifyPixels(s.silhouette, regionModel(s));
  int agree = 0, total = 0;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      if (!v.mask.at<uchar>(y, x)) continue;
      ++total;
      agree += labels.at<uchar>(y, x) == v.labels.at<uchar>(y, x);
    }
  CAPTURE(agree, total);
  CHECK(static_cast<double>(agree) / total > 0.9);
}

TEST_CASE("Step 1 on the subject's box gives the whole image's distance transform and torso",
          "[init]") {
  const FrontView v;
  // The subject in the middle, and shifted so that it touches the image's left and top edges.
  cv::Mat shifted = cv::Mat::zeros(v.mask.size(), CV_8UC1);
  const cv::Rect body = cv::boundingRect(v.mask);
  v.mask(body).copyTo(shifted(cv::Rect(0, 0, body.width, body.height)));
  for (const cv::Mat& mask : {v.mask, shifted}) {
    const Skeleton2d s = extractSkeleton2d(mask);
    // The same steps on the whole image, as OpenCV defines them.
    cv::Mat clean = cleanSilhouette(mask), dt;
    REQUIRE(clean.size() == mask.size());
    cv::distanceTransform(clean, dt, cv::DIST_L2, cv::DIST_MASK_5);
    double dt_max = 0;
    cv::Point at;
    cv::minMaxLoc(dt, nullptr, &dt_max, nullptr, &at);
    REQUIRE(s.dt.size() == mask.size());
    CHECK(cv::norm(s.dt, dt, cv::NORM_INF) == 0);
    CHECK(cv::countNonZero(s.silhouette != clean) == 0);
    CHECK(cv::countNonZero(s.torso_mask != (dt > 0.5 * dt_max)) == 0);
    CHECK(s.dt_max == dt_max);
    CHECK(s.p_dt_max == Eigen::Vector2d(at.x, at.y));
  }
}

TEST_CASE("Step 2's pruned search labels every pixel as the full search of Eq. (3) does",
          "[init]") {
  const FrontView v;
  const Skeleton2d s = extractSkeleton2d(v.mask);
  REQUIRE(s.ok);
  const std::vector<Region> regions = regionModel(s);
  const cv::Mat labels = classifyPixels(s.silhouette, regions);
  int differ = 0, total = 0;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      if (!s.silhouette.at<uchar>(y, x)) {
        differ += labels.at<uchar>(y, x) != 0;
        continue;
      }
      ++total;
      double best = 1e300;
      int label = 0;
      for (const Region& r : regions) {
        const double d = signedDistanceToRegion(Eigen::Vector2d(x, y), r);
        if (d < best) best = d, label = idx(r.part);
      }
      differ += labels.at<uchar>(y, x) != label;
    }
  CAPTURE(total);
  REQUIRE(total > 1000);
  CHECK(differ == 0);
}

TEST_CASE("point-to-polygon distance is zero on the boundary and negative inside", "[init]") {
  const Region r{{Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 0), Eigen::Vector2d(10, 4),
                  Eigen::Vector2d(0, 4)},
                 BodyPart::Torso};
  CHECK(signedDistanceToRegion({5, 2}, r) == Approx(-2));
  CHECK(signedDistanceToRegion({5, 0}, r) == Approx(0).margin(1e-12));
  CHECK(signedDistanceToRegion({13, 8}, r) == Approx(5));
}

TEST_CASE("the initial 3D pose of a standing frame is within 90 mm (Eq. 7) with the sides right",
          "[init]") {
  // The combo's first frame: standing, arms a little away from the body, feet apart. (Until
  // session 10 this was the first frame of a one-frame combo, a walking stride, where Step 1 took
  // the stepping leg for an arm and still came within 90 mm; it now refuses that view.)
  const Rig rig = rigPreset("he4");
  const Skeleton truth = builtinMotion("combo", 120, 60).frames[0];
  const SilhouetteSet sil = renderedSilhouettes(rig, truth);
  test::TempDir dir;
  Initializer init(rig, optionsFor(rig), dir.path());
  const InitResult r = init.run(sil);
  CAPTURE(r.reason);
  REQUIRE(r.ok);
  CHECK(r.height == Approx(1.75).margin(0.05));
  const double err = poseErrorMm(truth, r.pose);
  CAPTURE(err);
  CHECK(err < 90.0);
  // Left and right are the subject's own.
  CHECK((r.pose[Joint::LHip] - truth[Joint::LHip]).norm() <
        (r.pose[Joint::LHip] - truth[Joint::RHip]).norm());
  CHECK((r.pose[Joint::LWrist] - truth[Joint::LWrist]).norm() <
        (r.pose[Joint::LWrist] - truth[Joint::RWrist]).norm());
  // Equal left and right bone lengths.
  CHECK(r.pose.boneLength(Joint::LKnee) == Approx(r.pose.boneLength(Joint::RKnee)));
  CHECK(r.pose.boneLength(Joint::LWrist) == Approx(r.pose.boneLength(Joint::RWrist)));
  // Thigh and shin within 2 cm of the generator's (the labelled junction alone put the knees
  // 4 cm low: thigh 47 cm against 43).
  CHECK(std::fabs(r.pose.boneLength(Joint::LKnee) - truth.boneLength(Joint::LKnee)) < 0.02);
  CHECK(std::fabs(r.pose.boneLength(Joint::LAnkle) - truth.boneLength(Joint::LAnkle)) < 0.02);
}

TEST_CASE("the body fit moves a skewed initial skeleton onto the frame's voxels", "[init]") {
  // The generator's body at a walking frame, carved from the he4 rig; the start skews the torso the
  // way junction voxels do (hips shifted aside, shoulders tilted) and swings the arms 15 degrees.
  const Skeleton truth = builtinMotion("walk", 60, 60).frames[20];
  const LabelledCloud cloud = test::CarvedBody(rigPreset("he4")).carve(truth);

  Skeleton start = truth;
  const Eigen::Vector3d aside(0.0, 0.05, 0.0);
  for (Joint j : {Joint::LHip, Joint::LKnee, Joint::LAnkle}) start.set(j, start[j] + aside);
  for (Joint j : {Joint::LShoulder, Joint::LElbow, Joint::LWrist})
    start.set(j, start[j] - Eigen::Vector3d(0, 0, 0.04));
  for (const auto& [sh, el, wr] :
       {std::make_tuple(Joint::LShoulder, Joint::LElbow, Joint::LWrist),
        std::make_tuple(Joint::RShoulder, Joint::RElbow, Joint::RWrist)}) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(15 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
    for (Joint j : {el, wr}) start.set(j, start[sh] + R * (start[j] - start[sh]));
  }
  BodyModel model = BodyModel::fromSkeleton(start);
  Skeleton pose = start;
  REQUIRE(fitBodyToVoxels(cloud, test::gridOf(cloud), pose, model));
  CAPTURE(poseErrorMm(truth, start), poseErrorMm(truth, pose));
  CHECK(poseErrorMm(truth, start) > 35.0);
  // Measured 42 -> 21 mm with the init fit's 3 cm voxel reach; 42 -> 30 at tracking's 10 cm.
  CHECK(poseErrorMm(truth, pose) < 0.75 * poseErrorMm(truth, start));
  // The shoulders and hips came out square to the torso axis.
  const Eigen::Vector3d up = (pose[Joint::Neck] - pose[Joint::Pelvis]).normalized();
  CHECK(std::abs((pose[Joint::LShoulder] - pose[Joint::RShoulder]).normalized().dot(up)) < 1e-6);
  CHECK(std::abs((pose[Joint::LHip] - pose[Joint::RHip]).normalized().dot(up)) < 1e-6);
}

TEST_CASE("the template initialisation finds a subject whose arms stay by the body", "[init]") {
  // A walking frame of the generator's body, arms by its sides: the paper's 2D skeleton needs them
  // away from the torso. The template, placed and fitted, comes close, facing the right way.
  const Motion walk = builtinMotion("walk", 60, 60);
  const test::CarvedBody capture(rigPreset("he4"));
  for (int f : {5, 35}) {
    const Skeleton& truth = walk.frames[f];
    const LabelledCloud cloud = capture.carve(truth);
    const TemplateInit t = initFromTemplate(cloud, test::gridOf(cloud));
    REQUIRE(t.ok);
    CAPTURE(f, t.reason, poseErrorMm(truth, t.pose));
    CHECK(poseErrorMm(truth, t.pose) < 60.0);
    // Facing: the left shoulder is on the subject's left.
    CHECK((t.pose[Joint::LShoulder] - truth[Joint::LShoulder]).norm() <
          (t.pose[Joint::LShoulder] - truth[Joint::RShoulder]).norm());
  }
}

TEST_CASE("the template faces the way the soles point where the fitted feet and knees mislead",
          "[init][shared]") {
  if (test::sharedDir().empty()) {
    WARN("skipped: ../shared/data is absent");
    return;
  }
  // CMU 13_11 (a forward jump) frame 29, standing before it, as tracking first meets it after 30
  // frames the paper's initialisation refuses (the arms by the body). Until session 14 the fitted
  // feet and knees chose the facing here and chose it wrong (the template 150 degrees round, and
  // tracking 243 mm over 120 frames); the soles point within 5 degrees of the truth's forward. The
  // template's left-right axis (the shoulder band's) is 30 degrees off here: the facing is checked
  // to 45.
  test::TempDir dir;
  const auto jump = renderedClip(dir, "cmu_dazfriendly/13_11.bvh");
  const int f = 29;
  const Skeleton truth = jump->truth().at(f).pose;
  const LabelledCloud cloud = test::CarvedBody(jump->rig()).carve(masksOf(jump->frame(f)));
  const TemplateInit t = initFromTemplate(cloud, test::gridOf(cloud), *jump->rig().subject_height);
  REQUIRE(t.ok);
  CAPTURE(t.reason, poseErrorMm(truth, t.pose));
  CHECK_THAT(t.reason, Catch::Contains("soles"));
  CHECK((t.pose[Joint::LShoulder] - truth[Joint::LShoulder]).norm() <
        (t.pose[Joint::LShoulder] - truth[Joint::RShoulder]).norm());
  CHECK(truthFacing(t.pose).dot(truthFacing(truth)) > std::cos(45 * M_PI / 180));
  CHECK(poseErrorMm(truth, t.pose) < 80.0);
  const auto soles = feetPointing(cloud, test::gridOf(cloud), *jump->rig().subject_height);
  REQUIRE(soles);
  CHECK(soles->dot(truthFacing(truth)) > std::cos(10 * M_PI / 180));  // measured 4 degrees
}

TEST_CASE("the sides are resolved in 3D for the arms and the legs apart", "[init]") {
  // A walking frame's voxels labelled with the generator's parts (right labels), then the left and
  // right labels exchanged for the arms alone, or for the legs alone: one view's image sides can
  // disagree so for the two. Each is swapped back and nothing else; right labels stay.
  const Skeleton truth = builtinMotion("walk", 60, 60).frames[20];
  LabelledCloud right = test::CarvedBody(rigPreset("he4")).carve(truth);
  labelByNearestPart(right, truth);
  auto differing = [&](const LabelledCloud& c) {
    int n = 0;
    for (std::size_t i = 0; i < c.size(); ++i) n += c[i].label != right[i].label;
    return n;
  };
  for (const LimbSides exchanged :
       {LimbSides{true, false, false}, LimbSides{false, true, true}, LimbSides{}}) {
    LabelledCloud cloud = right;
    for (VoxelPoint& v : cloud)
      v.label =
          static_cast<std::uint32_t>(idx(mirrorPart(static_cast<BodyPart>(v.label), exchanged)));
    CAPTURE(exchanged.arms, exchanged.thighs, exchanged.shins);
    SideVotes after;
    const LimbSides swapped = resolveSides(cloud, truthFacing(truth), &after);
    CHECK(swapped.arms == exchanged.arms);
    CHECK(swapped.thighs == exchanged.thighs);
    CHECK(swapped.shins == exchanged.shins);
    CHECK(differing(cloud) == 0);
    // The votes it reports for the swapped labels are those the labels now give.
    const SideVotes now = sideVotes(cloud, truthFacing(truth));
    CHECK(after.arms == Approx(now.arms).margin(1e-6));
    CHECK(after.legs == Approx(now.legs).margin(1e-6));
    CHECK(after.shins == Approx(now.shins).margin(1e-6));
  }
}

TEST_CASE(
    "the body fit keeps the knees on the legs, not on the phantom legs the visual hull carves "
    "between them",
    "[init]") {
  // Legs apart, seen by the he4 rig's four diagonal cameras: the visual hull holds two phantom legs
  // at knee height, in front of and behind the gap between the real ones, which no silhouette can
  // rule out. Started from the truth, the fit's short voxel reach leaves the knees where they are;
  // tracking's 10 cm reach pulls them in towards the phantoms (less since the voxel term weighs
  // 0.3 of the rest: articulated_fit.h).
  const Skeleton truth = builtinMotion("gestures", 120, 60).frames[0];
  const LabelledCloud cloud = test::CarvedBody(rigPreset("he4")).carve(truth);
  auto kneesIn = [&](double reach) {
    BodyFitOptions o;
    o.voxel_reach = reach;
    const Skeleton pose = fittedBody(cloud, truth, o);
    const double truth_apart = (truth[Joint::LKnee] - truth[Joint::RKnee]).norm();
    return truth_apart -
           (pose[Joint::LKnee] - pose[Joint::RKnee]).norm();  // metres closer together
  };
  const BodyFitOptions defaults;
  CAPTURE(kneesIn(defaults.voxel_reach), kneesIn(0.10));
  // Measured: 0.4 cm closer together at the default reach, 1.0 cm at 10 cm (2.9 cm with the voxel
  // term at weight 1).
  CHECK(std::abs(kneesIn(defaults.voxel_reach)) < 0.006);
  CHECK(kneesIn(0.10) > std::abs(kneesIn(defaults.voxel_reach)) + 0.004);
}

TEST_CASE("given the height, the body fit measures the arms from the hands' tips", "[init]") {
  // Arms away from the body; the start's upper arms and forearms 15% long, as the junctions leave
  // them when the 2D skeleton's prior proportions do not fit the subject. Fitted with the height,
  // the arms come back to within 3 cm of their true length (what the hand past the wrist, taken as
  // 0.108 H, and the 0.535 share leave); without it the lengths are kept and the wrists stay off.
  const Skeleton truth = builtinMotion("gestures", 120, 60).frames[0];
  const LabelledCloud cloud = test::CarvedBody(rigPreset("he4")).carve(truth);
  Skeleton start = truth;
  for (const LimbChain& arm : {kLimbChains[0], kLimbChains[1]}) {
    start.set(arm.b, truth[arm.a] + 1.15 * (truth[arm.b] - truth[arm.a]));
    start.set(arm.c, start[arm.b] + 1.15 * (truth[arm.c] - truth[arm.b]));
  }
  auto fitted = [&](double height) {
    BodyFitOptions o;
    o.height = height;
    return fittedBody(cloud, start, o);
  };
  auto armLength = [](const Skeleton& s, const LimbChain& arm) {
    return s.boneLength(arm.b) + s.boneLength(arm.c);
  };
  const Skeleton measured = fitted(1.75), kept = fitted(0.0);
  for (const LimbChain& arm : {kLimbChains[0], kLimbChains[1]}) {
    CAPTURE(jointName(arm.c), armLength(truth, arm), armLength(measured, arm),
            armLength(kept, arm));
    CHECK(std::abs(armLength(measured, arm) - armLength(truth, arm)) < 0.03);
    CHECK(armLength(kept, arm) == Approx(armLength(start, arm)).epsilon(1e-6));
    CHECK((measured[arm.c] - truth[arm.c]).norm() < 0.05);
    CHECK((kept[arm.c] - truth[arm.c]).norm() > (measured[arm.c] - truth[arm.c]).norm() + 0.02);
  }
}

TEST_CASE(
    "given the height, the body fit finds the short torso and long neck of a subject built so",
    "[init]") {
  // The combo's first frame on a subject whose neck joint sits 12 cm lower and shoulders (arms with
  // them) 9 cm lower than the built-in body's, head and pelvis where they were: a torso 0.38 m long
  // against 0.50, a neck 0.28 m from the head centre against 0.16 (CMU 12_03's skeleton: 0.30 and
  // 0.26 m). Initialised from its silhouettes, the start's neck is 13 cm high (the junctions and
  // the anthropometric ranges). Fitted with the height, the lowered neck explains the voxels
  // clearly better and is taken; without it the start's neck stays off. On the built-in body the
  // search leaves the neck as it was.
  const Rig rig = rigPreset("he4");
  const test::CarvedBody carver(rig);
  const Skeleton normal = builtinMotion("combo", 120, 60).frames[0];
  const Eigen::Vector3d down = -(normal[Joint::Neck] - normal[Joint::Pelvis]).normalized();
  Skeleton short_torso = normal;
  short_torso.set(Joint::Neck, normal[Joint::Neck] + 0.12 * down);
  for (Joint j : {Joint::LShoulder, Joint::RShoulder, Joint::LElbow, Joint::RElbow, Joint::LWrist,
                  Joint::RWrist})
    short_torso.set(j, normal[j] + 0.09 * down);

  struct Fitted {
    Skeleton with_height, without;
  };
  auto fitted = [&](const Skeleton& truth) {
    const SilhouetteSet sil = renderedSilhouettes(rig, truth);
    test::TempDir dir;
    const InitResult r = Initializer(rig, optionsFor(rig), dir.path()).run(sil);
    CAPTURE(r.reason);
    REQUIRE(r.ok);
    const LabelledCloud cloud = carver.carve(sil.masks);
    auto fit = [&](double height) {
      BodyFitOptions o;
      o.height = height;
      o.across = r.across;
      BodyModel model = r.model;
      Skeleton pose = r.pose;
      REQUIRE(fitBodyToVoxels(cloud, test::gridOf(cloud), pose, model, o));
      return pose;
    };
    return Fitted{fit(r.height), fit(0.0)};
  };
  auto neckOff = [](const Skeleton& pose, const Skeleton& truth) {
    return (pose[Joint::Neck] - truth[Joint::Neck]).norm();
  };

  // The joints the neck search moves: head, neck and shoulders (the arms' fit is another matter).
  auto upperOff = [](const Skeleton& pose, const Skeleton& truth) {
    double sum = 0;
    for (Joint j : {Joint::Head, Joint::Neck, Joint::LShoulder, Joint::RShoulder})
      sum += (pose[j] - truth[j]).norm();
    return sum / 4;
  };
  const Fitted s = fitted(short_torso);
  CAPTURE(neckOff(s.with_height, short_torso), neckOff(s.without, short_torso),
          upperOff(s.with_height, short_torso), upperOff(s.without, short_torso));
  // Measured: the neck 1.9 cm off with the height, 6.0 cm without; the four joints 2.1 and 5.1.
  CHECK(neckOff(s.with_height, short_torso) < 0.04);
  CHECK(neckOff(s.without, short_torso) > neckOff(s.with_height, short_torso) + 0.03);
  CHECK(upperOff(s.with_height, short_torso) < upperOff(s.without, short_torso) - 0.02);

  const Fitted n = fitted(normal);
  CAPTURE(neckOff(n.with_height, normal), neckOff(n.without, normal));
  CHECK((n.with_height[Joint::Neck] - n.without[Joint::Neck]).norm() < 0.01);
}

TEST_CASE(
    "legs fitted with their sides swapped are told by the voxels fitting better the other way "
    "round",
    "[init]") {
  // Strides of the built-in walk, carved. Fitted from the truth, the legs swapped cost more than
  // the truth's; from the truth with its knees and ankles exchanged (the left thigh running to the
  // right knee), swapping them back costs less, and the pose is refused.
  const auto walk = builtinMotion("walk", 60, 60);
  for (int f : {10, 25, 40}) {
    const Skeleton& truth = walk.frames[f];
    const LabelledCloud cloud = test::CarvedBody(rigPreset("he4")).carve(truth);
    Skeleton crossed = truth;
    for (const auto& [l, r] : {std::make_pair(Joint::LKnee, Joint::RKnee),
                               std::make_pair(Joint::LAnkle, Joint::RAnkle)}) {
      crossed.set(l, truth[r]);
      crossed.set(r, truth[l]);
    }
    const double right =
        legsSwappedCostRatio(cloud, test::gridOf(cloud), truth, BodyModel::fromSkeleton(truth));
    const double wrong =
        legsSwappedCostRatio(cloud, test::gridOf(cloud), crossed, BodyModel::fromSkeleton(crossed));
    CAPTURE(f, right, wrong, (truth[Joint::LAnkle] - truth[Joint::RAnkle]).norm());
    CHECK(right > 1.05);
    CHECK(wrong < 0.95);
    CHECK_FALSE(legsSidesRefusal(cloud, test::gridOf(cloud), truth, BodyModel::fromSkeleton(truth),
                                 {}, {}));
    CHECK(legsSidesRefusal(cloud, test::gridOf(cloud), crossed, BodyModel::fromSkeleton(crossed),
                           {}, {})
              .check == InitCheck::LegsSides);
  }
}

TEST_CASE("the facing from the feet points where the subject faces, through a walking stride",
          "[init]") {
  // Carved frames of the built-in walk, labelled with the generator's parts; the fallback points
  // backwards, so a frame whose feet do not tell fails too.
  const auto walk = builtinMotion("walk", 60, 60);
  int right = 0, frames = 0;
  for (int f = 0; f < 60; f += 4, ++frames) {
    const Skeleton& truth = walk.frames[f];
    LabelledCloud cloud = test::CarvedBody(rigPreset("he4")).carve(truth);
    labelByNearestPart(cloud, truth);
    const Eigen::Vector3d forward = truthFacing(truth);
    const std::optional<Eigen::Vector3d> facing = facingFromFeet(cloud, 1.75, -forward);
    CAPTURE(f, forward.transpose().eval());
    if (facing && facing->dot(forward) > std::cos(45 * M_PI / 180)) ++right;
  }
  // Every frame within 45 degrees. (A regression guard: the foot's centroid, the rule until session
  // 11, passes here too; it failed on the MakeHuman combo's frame 38, where this rule does not.)
  CHECK(right == frames);
}

TEST_CASE("the facing from the feet follows rasterised feet at any turn, within a few degrees",
          "[init]") {
  // standingFeet on the 2 cm grid, turned through the circle, each voxel labelled with the shin
  // nearest it. The one voxel farthest from the shin is off by up to 11.5 degrees; the feet's axes
  // are not.
  double worst = 0;
  for (int degrees = 0; degrees < 360; degrees += 7) {
    const double turn = degrees * M_PI / 180;
    const Eigen::Vector2d toe(std::cos(turn), std::sin(turn)), left(-toe.y(), toe.x());
    const Eigen::Vector2d apart[2] = {0.12 * left, -0.12 * left};
    const Eigen::Vector2d both[2] = {toe, toe};
    LabelledCloud feet = standingFeet(apart, both);
    for (VoxelPoint& v : feet) {
      const Eigen::Vector2d p(v.x, v.y);
      const BodyPart leg =
          (p - apart[0]).norm() < (p - apart[1]).norm() ? BodyPart::LLowerLeg : BodyPart::RLowerLeg;
      v.label = static_cast<std::uint32_t>(idx(leg));
    }
    const auto facing = facingFromFeet(feet, 1.75, Eigen::Vector3d(-toe.x(), -toe.y(), 0));
    REQUIRE(facing);
    worst = std::max(worst, std::acos(std::min(1.0, facing->head<2>().dot(toe))) * 180 / M_PI);
  }
  CAPTURE(worst);
  CHECK(worst < 2.5);
}

TEST_CASE("the facing from the feet is refused when the two feet point opposite ways", "[init]") {
  const Eigen::Vector2d apart[2] = {{0.1, 0.0}, {-0.1, 0.0}};
  const Eigen::Vector3d fallback(1, 0, 0);
  const Eigen::Vector2d ahead[2] = {{0, -1},
                                    {0.2, -1}};  // both towards -y, the right one turned out
  const auto facing = facingFromFeet(twoShins(apart, ahead), 1.75, fallback);
  REQUIRE(facing);
  CHECK(facing->dot(Eigen::Vector3d(0, -1, 0)) >
        std::cos(20 * M_PI / 180));  // the mean of 0 and 11 degrees, and the toes' corners
  const Eigen::Vector2d opposite[2] = {{0, -1}, {0, 1}};
  CHECK_FALSE(facingFromFeet(twoShins(apart, opposite), 1.75, fallback));
}

TEST_CASE("the side votes measure how far the labelled-left shin lies to the subject's left",
          "[init]") {
  // Facing -y, the subject's left (up x forward) is +x.
  const Eigen::Vector3d facing(0, -1, 0);
  const Eigen::Vector2d toes[2] = {{0, -1}, {0, -1}};
  const Eigen::Vector2d apart[2] = {{0.06, 0.0}, {-0.06, 0.0}},
                        swapped[2] = {{-0.06, 0.0}, {0.06, 0.0}};
  const Eigen::Vector2d in_line[2] = {{0.0, -0.3}, {0.005, 0.3}};  // a stride, the feet in line
  CHECK(sideVotes(twoShins(apart, toes), facing).shins == Approx(0.12).margin(0.005));
  CHECK(sideVotes(twoShins(swapped, toes), facing).shins == Approx(-0.12).margin(0.005));
  CHECK(std::abs(sideVotes(twoShins(in_line, toes), facing).shins) < 0.01);

  // Thighs 0.3 m apart on their right sides above shins 0.12 m apart on the wrong ones (the legs
  // crossing in depth): the shins alone are swapped, and the votes reported after are those of the
  // swapped labels.
  LabelledCloud legs = twoShins(swapped, toes);
  for (double z = 0.51; z < 0.9; z += 0.02)
    for (const auto& [x, part] :
         {std::make_pair(0.15, BodyPart::LUpperLeg), std::make_pair(-0.15, BodyPart::RUpperLeg)}) {
      VoxelPoint v;
      v.x = static_cast<float>(x), v.y = 0.0f, v.z = static_cast<float>(z);
      v.label = static_cast<std::uint32_t>(idx(part));
      legs.push_back(v);
    }
  SideVotes after;
  const LimbSides swap = resolveSides(legs, facing, &after);
  CHECK(swap.shins);
  CHECK_FALSE(swap.thighs);
  const SideVotes now = sideVotes(legs, facing);
  CHECK(now.shins == Approx(0.12).margin(0.005));
  CHECK(after.shins == Approx(now.shins).margin(1e-6));
  CHECK(after.legs == Approx(now.legs).margin(1e-6));
}

TEST_CASE("a stride whose feet stand in line is refused: which shin is left is not known",
          "[init]") {
  // Walking frames rendered into he4, and the same frames with the knees and ankles moved across
  // onto the pelvis's line of travel, the feet in line: Step 6 waits for another frame there
  // rather than guess the shins' sides (CMU 07_01 frame 92: 0.4 cm apart, its shins swapped).
  const Rig rig = rigPreset("he4");
  test::TempDir dir;
  const Initializer init(rig, optionsFor(rig), dir.path());
  auto run = [&](const Skeleton& pose) { return init.run(renderedSilhouettes(rig, pose)); };
  const auto walk = builtinMotion("walk", 60, 60);
  for (int f : {21, 24}) {
    const Skeleton& truth = walk.frames[f];
    const InitResult as_walked = run(truth);
    CAPTURE(f, as_walked.reason);
    REQUIRE(as_walked.ok);
    CHECK((as_walked.pose[Joint::LAnkle] - truth[Joint::LAnkle]).norm() <
          (as_walked.pose[Joint::LAnkle] - truth[Joint::RAnkle]).norm());
    Skeleton in_line = truth;
    const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(truthFacing(truth));
    for (Joint j : {Joint::LKnee, Joint::RKnee, Joint::LAnkle, Joint::RAnkle})
      in_line.set(j, truth[j] - (truth[j] - truth[Joint::Pelvis]).dot(left) * left);
    const InitResult r = run(in_line);
    CHECK_FALSE(r.ok);
    CHECK_THAT(r.reason, Catch::Contains("in line"));
  }
}

TEST_CASE("a frame whose feet point opposite ways is refused: where the subject faces is not known",
          "[init]") {
  // Walking frames rendered into he4, and the same frames with the left foot turned round about its
  // ankle to point backwards: the feet give no facing, and Step 6 waits for another frame rather
  // than take left from right from the chosen view's guess (the built-in combo's frame 16 was
  // mirrored so, at 243 mm).
  const Rig rig = rigPreset("he4");
  test::TempDir dir;
  const Initializer init(rig, optionsFor(rig), dir.path());
  const auto walk = builtinMotion("walk", 60, 60);
  const Eigen::Matrix3d half_turn =
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int f : {21, 24}) {
    const Skeleton& truth = walk.frames[f];
    std::vector<Ellipsoid> body = proceduralBody(truth, BodyBuild{});
    REQUIRE(init.run(renderedSilhouettes(rig, body)).ok);
    // The left foot: the left shin's longest ellipsoid.
    auto foot = body.end();
    for (auto e = body.begin(); e != body.end(); ++e)
      if (e->part == BodyPart::LLowerLeg &&
          (foot == body.end() || e->radii.maxCoeff() > foot->radii.maxCoeff()))
        foot = e;
    REQUIRE(foot != body.end());
    const Eigen::Vector3d ankle = truth[Joint::LAnkle];
    foot->centre = ankle + half_turn * (foot->centre - ankle);
    foot->axes = half_turn * foot->axes;
    const InitResult r = init.run(renderedSilhouettes(rig, body));
    CAPTURE(f);
    CHECK_FALSE(r.ok);
    CHECK_THAT(r.reason, Catch::Contains("opposite ways"));
  }
}

TEST_CASE("the initial ankles stand on the feet, not on the visual hull's phantom volume",
          "[init]") {
  // The voxels of a standing frame labelled with the generator's parts; then a phantom blob ahead
  // of and between the feet at shin height, labelled left shin, as a visual hull from four diagonal
  // cameras keeps one. The ankles do not move towards it. (Along the shin's axis through all its
  // voxels, as until session 10, the left ankle moved 16 cm.)
  const Skeleton truth = builtinMotion("combo", 120, 60).frames[0];
  LabelledCloud cloud = test::CarvedBody(rigPreset("he4")).carve(truth);
  labelByNearestPart(cloud, truth);
  const Pose3d clean = poseFromLabelledVoxels(cloud, test::gridOf(cloud), 1.75);
  REQUIRE(clean.ok);
  const Eigen::Vector3d feet = 0.5 * (truth[Joint::LAnkle] + truth[Joint::RAnkle]);
  const Eigen::Vector3d forward = truthFacing(truth),
                        left = Eigen::Vector3d::UnitZ().cross(forward);
  // On the carving grid, as a visual hull's phantom voxels are: each at the centre of its cell.
  const VoxelGrid grid = test::gridOf(cloud);
  std::set<std::tuple<int, int, int>> taken;
  for (const VoxelPoint& v : cloud) {
    const Eigen::Vector3i c = grid.cellOf(v);
    taken.emplace(c.x(), c.y(), c.z());
  }
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3i c = grid.cellOf(
            Eigen::Vector3d(feet + forward * (0.12 + 0.02 * i) + left * (0.02 * j - 0.05) +
                            Eigen::Vector3d(0, 0, 0.10 + 0.02 * k - feet.z())));
        if (!taken.emplace(c.x(), c.y(), c.z()).second) continue;
        const Eigen::Vector3d p = grid.centre(c);
        VoxelPoint v;
        v.x = static_cast<float>(p.x()), v.y = static_cast<float>(p.y()),
        v.z = static_cast<float>(p.z());
        v.label = static_cast<std::uint32_t>(idx(BodyPart::LLowerLeg));
        cloud.push_back(v);
      }
  const Pose3d p = poseFromLabelledVoxels(cloud, grid, 1.75);
  REQUIRE(p.ok);
  CAPTURE((p.pose[Joint::LAnkle] - clean.pose[Joint::LAnkle]).transpose().eval());
  CHECK((p.pose[Joint::LAnkle] - clean.pose[Joint::LAnkle]).norm() < 0.02);
  CHECK((p.pose[Joint::RAnkle] - clean.pose[Joint::RAnkle]).norm() < 0.02);
  // And the ankles of the clean voxels are the subject's, to within the foot's reach ahead of them.
  CHECK((clean.pose[Joint::LAnkle] - truth[Joint::LAnkle]).norm() < 0.10);
  CHECK((clean.pose[Joint::RAnkle] - truth[Joint::RAnkle]).norm() < 0.10);
}

TEST_CASE("the initial shoulders stay near the neck when the arms hang against the torso",
          "[init]") {
  // A standing frame with both arms hanging straight down against the torso's sides, its voxels
  // labelled with the generator's parts, except that the upper arms' top 12 cm are torso: Step 2's
  // torso region takes them in when the arms hang close (CMU 07_01 walking: the upper-arm labels
  // begin 8-14 cm below the shoulder joints). The torso/upper-arm junction then starts low and runs
  // down the torso's side; its highest third gave shoulders 0.10 H below the neck there (truth
  // 0.03 H) until session 12.
  Skeleton truth = builtinMotion("combo", 120, 60).frames[0];
  const Eigen::Vector3d down = -(truth[Joint::Neck] - truth[Joint::Pelvis]).normalized();
  for (const auto& [shoulder, elbow, wrist] :
       {std::make_tuple(Joint::LShoulder, Joint::LElbow, Joint::LWrist),
        std::make_tuple(Joint::RShoulder, Joint::RElbow, Joint::RWrist)}) {
    truth.set(elbow, truth[shoulder] + truth.boneLength(elbow) * down);
    truth.set(wrist, truth[elbow] + truth.boneLength(wrist) * down);
  }
  LabelledCloud cloud = test::CarvedBody(rigPreset("he4")).carve(truth);
  labelByNearestPart(cloud, truth);
  for (VoxelPoint& v : cloud) {
    const BodyPart part = static_cast<BodyPart>(v.label);
    const Joint shoulder = part == BodyPart::LUpperArm ? Joint::LShoulder : Joint::RShoulder;
    if ((part == BodyPart::LUpperArm || part == BodyPart::RUpperArm) &&
        v.z > truth[shoulder].z() - 0.12)
      v.label = static_cast<std::uint32_t>(idx(BodyPart::Torso));
  }
  const double H = 1.75;
  const Pose3d p = poseFromLabelledVoxels(cloud, test::gridOf(cloud), H);
  CAPTURE(p.reason);
  REQUIRE(p.ok);
  for (Joint j : {Joint::LShoulder, Joint::RShoulder}) {
    CAPTURE(jointName(j), p.pose[j].z() - truth[j].z(), p.pose[Joint::Neck].z() - p.pose[j].z());
    CHECK(p.pose[Joint::Neck].z() - p.pose[j].z() < 0.061 * H);
    CHECK(std::fabs(p.pose[j].z() - truth[j].z()) < 0.07);
  }
}

TEST_CASE("the standing checks name what is not a standing pose, each with its own check",
          "[init]") {
  const Skeleton truth = builtinMotion("combo", 120, 60).frames[0];
  CHECK_FALSE(standingPoseRefusal(truth, 1.75));
  // The left shin set at an angle from straight down, towards the front, its length kept.
  auto shinAt = [&](double degrees) {
    Skeleton s = truth;
    const double a = degrees * M_PI / 180, length = truth.boneLength(Joint::LAnkle);
    s.set(Joint::LAnkle, s[Joint::LKnee] + length * (std::sin(a) * truthFacing(truth) -
                                                     std::cos(a) * Eigen::Vector3d::UnitZ()));
    return s;
  };
  CHECK_FALSE(standingPoseRefusal(shinAt(50), 1.75));  // a step
  CHECK(standingPoseRefusal(shinAt(70), 1.75).check == InitCheck::ShinsDown);
  CHECK_THAT(standingPoseRefusal(shinAt(70), 1.75).detail, Catch::Contains("l_ankle"));
  // Its threshold is the option's: a looser cosine lets the same shin through.
  InitCheckLimits loose;
  loose.min_shin_down_cos = 0.3;
  CHECK_FALSE(standingPoseRefusal(shinAt(70), 1.75, loose));
  Skeleton upside = truth;
  std::swap(upside.position[idx(Joint::Head)], upside.position[idx(Joint::Pelvis)]);
  CHECK(standingPoseRefusal(upside, 1.75).check == InitCheck::Upright);
  // The left knee moved next to the right one (its shin still hanging down to its own ankle).
  Skeleton crossed = truth;
  const Eigen::Vector3d inwards = (truth[Joint::RKnee] - truth[Joint::LKnee]).normalized();
  crossed.set(Joint::LKnee, truth[Joint::RKnee] - 0.07 * inwards);  // 0.04 H
  CHECK(standingPoseRefusal(crossed, 1.75).check == InitCheck::KneesApart);
  crossed.set(Joint::LKnee, truth[Joint::RKnee] - 0.12 * inwards);  // 0.069 H: knees together
  CHECK_FALSE(standingPoseRefusal(crossed, 1.75));
  // A crouch, both knees 12 cm ahead of their hips and ankles; mirrored (left and right exchanged,
  // as a pose read facing the wrong way), they bend backwards.
  Skeleton crouch = truth;
  for (Joint knee : {Joint::LKnee, Joint::RKnee})
    crouch.set(knee, crouch[knee] + 0.12 * truthFacing(truth));
  CHECK_FALSE(fittedPoseRefusal(crouch, 1.75));
  Skeleton mirrored = crouch;
  for (const auto& [l, r] :
       {std::make_pair(Joint::LShoulder, Joint::RShoulder),
        std::make_pair(Joint::LElbow, Joint::RElbow), std::make_pair(Joint::LWrist, Joint::RWrist),
        std::make_pair(Joint::LHip, Joint::RHip), std::make_pair(Joint::LKnee, Joint::RKnee),
        std::make_pair(Joint::LAnkle, Joint::RAnkle)})
    std::swap(mirrored.position[idx(l)], mirrored.position[idx(r)]);
  CHECK(fittedPoseRefusal(mirrored, 1.75).check == InitCheck::KneesForward);
  CHECK_FALSE(
      standingPoseRefusal(mirrored, 1.75));  // the junctions' pose, before the fit, is not asked
  // One knee a little behind its line (5 cm, as fitted MakeHuman knees sit) is no fault.
  Skeleton straight = truth;
  for (Joint knee : {Joint::LKnee, Joint::RKnee})
    straight.set(knee, straight[knee] - 0.05 * truthFacing(truth));
  CHECK_FALSE(fittedPoseRefusal(straight, 1.75));
}

TEST_CASE(
    "the chest's widest direction is the subject's left-right axis, and the body fit squares the "
    "torso to it",
    "[init]") {
  // A standing frame turned 30 degrees about the vertical, carved; the start turns the shoulders
  // and hips (with the arms and legs) 20 degrees further, as junction voxels from one view can.
  Skeleton truth = builtinMotion("combo", 120, 60).frames[0];
  turn(truth, Joint::Pelvis,
       {Joint::Head, Joint::Neck, Joint::LShoulder, Joint::RShoulder, Joint::LElbow, Joint::RElbow,
        Joint::LWrist, Joint::RWrist, Joint::LHip, Joint::RHip, Joint::LKnee, Joint::RKnee,
        Joint::LAnkle, Joint::RAnkle},
       Eigen::Vector3d::UnitZ(), 30);
  const LabelledCloud cloud = test::CarvedBody(rigPreset("he4")).carve(truth);
  const auto across = chestAcross(cloud, truth);
  REQUIRE(across);
  const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(truthFacing(truth));
  auto degreesFrom = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::min(1.0, std::fabs(a.normalized().dot(b.normalized())))) * 180 / M_PI;
  };
  CHECK(degreesFrom(*across, left) < 12.0);  // measured 9.6: the visual hull's own shape

  Skeleton start = truth;
  const Joint turned[] = {Joint::LShoulder, Joint::RShoulder, Joint::LElbow, Joint::RElbow,
                          Joint::LWrist,    Joint::RWrist,    Joint::LHip,   Joint::RHip,
                          Joint::LKnee,     Joint::RKnee,     Joint::LAnkle, Joint::RAnkle};
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (Joint j : turned) {
    const Joint centre = j == Joint::LHip || j == Joint::RHip || j == Joint::LKnee ||
                                 j == Joint::RKnee || j == Joint::LAnkle || j == Joint::RAnkle
                             ? Joint::Pelvis
                             : Joint::Neck;
    start.set(j, truth[centre] + R * (truth[j] - truth[centre]));
  }
  REQUIRE(degreesFrom(start[Joint::LShoulder] - start[Joint::RShoulder], left) > 15.0);
  BodyFitOptions with;
  with.across = across;
  Skeleton squared = start;
  BodyModel model = BodyModel::fromSkeleton(start);
  REQUIRE(fitBodyToVoxels(cloud, test::gridOf(cloud), squared, model, with));
  // Without the axis the fit keeps the turn the start has.
  Skeleton own = start;
  BodyModel own_model = BodyModel::fromSkeleton(start);
  REQUIRE(fitBodyToVoxels(cloud, test::gridOf(cloud), own, own_model));
  const double turned_with =
      degreesFrom(squared[Joint::LShoulder] - squared[Joint::RShoulder], left);
  const double turned_own = degreesFrom(own[Joint::LShoulder] - own[Joint::RShoulder], left);
  CAPTURE(turned_with, turned_own, poseErrorMm(truth, start), poseErrorMm(truth, squared),
          poseErrorMm(truth, own));
  CHECK(turned_with < 12.0);
  CHECK(turned_with < turned_own - 5.0);
  CHECK(poseErrorMm(truth, squared) < 0.6 * poseErrorMm(truth, start));
}

TEST_CASE(
    "the body fit's axis: the feet's however far the junctions turned, the chest's only near them",
    "[init]") {
  // On the 2 cm grid: an elliptical torso (half-axes 16 and 10 cm, its long axis at `chest_deg`)
  // from 0.9 to 1.5 m on two legs, round columns to the floor (no foot's shape), or with feet 24 cm
  // long pointing at `feet_deg`. The pose's shoulders and hips lie along x.
  auto body = [](double chest_deg, std::optional<double> feet_deg) {
    const Eigen::Vector2d c(std::cos(chest_deg * M_PI / 180), std::sin(chest_deg * M_PI / 180)),
        cs(-c.y(), c.x());
    Eigen::Vector2d toe(0, 0);
    if (feet_deg)
      toe = Eigen::Vector2d(std::cos(*feet_deg * M_PI / 180), std::sin(*feet_deg * M_PI / 180));
    LabelledCloud cloud;
    for (int i = -30; i < 30; ++i)
      for (int j = -30; j < 30; ++j)
        for (int k = 0; k < 75; ++k) {
          const Eigen::Vector3d p(0.02 * i + 0.01, 0.02 * j + 0.01, 0.02 * k + 0.01);
          const Eigen::Vector2d q = p.head<2>();
          bool inside =
              p.z() > 0.9 && std::pow(q.dot(c) / 0.16, 2) + std::pow(q.dot(cs) / 0.10, 2) <= 1.0;
          for (double side : {-0.1, 0.1}) {
            const Eigen::Vector2d ankle = Eigen::Vector2d(side, 0);
            inside = inside || (p.z() <= 0.9 && (q - ankle).norm() <= 0.05);
            const double along = (q - ankle).dot(toe),
                         across = std::abs((q - ankle).dot(Eigen::Vector2d(-toe.y(), toe.x())));
            inside = inside || (feet_deg && p.z() < 0.04 && along >= -0.04 && along <= 0.20 &&
                                across <= 0.04);
          }
          if (inside)
            cloud.push_back(VoxelPoint(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                       static_cast<float>(p.z())));
        }
    return cloud;
  };
  Skeleton pose = builtinMotion("balance", 1, 60).frames[0];
  pose.set(Joint::Pelvis, {0, 0, 0.95});
  pose.set(Joint::Neck, {0, 0, 1.45});
  pose.set(Joint::LShoulder, {0.18, 0, 1.42});
  pose.set(Joint::RShoulder, {-0.18, 0, 1.42});
  pose.set(Joint::LHip, {0.09, 0, 0.95});
  pose.set(Joint::RHip, {-0.09, 0, 0.95});
  auto degreesFromX = [](const Eigen::Vector3d& a) {
    return std::acos(std::min(1.0, std::abs(a.normalized().x()))) * 180 / M_PI;
  };
  // The chest 20 degrees from the junctions' line: its axis is taken.
  const auto near =
      bodyFitAcross(body(20, std::nullopt), test::gridOf(body(20, std::nullopt)), 1.75, pose);
  REQUIRE(near);
  CHECK(std::abs(degreesFromX(*near) - 20) < 5);
  CHECK(near->z() == 0.0);
  // 70 degrees from it (a round band's axis at random): none, the fit keeps the junctions' line.
  CHECK_FALSE(
      bodyFitAcross(body(70, std::nullopt), test::gridOf(body(70, std::nullopt)), 1.75, pose));
  // Feet pointing 10 degrees from the y axis: across them, 80 degrees from the junctions' line and
  // whatever the chest says.
  const auto feet = bodyFitAcross(body(70, 100.0), test::gridOf(body(70, 100.0)), 1.75, pose);
  REQUIRE(feet);
  CHECK(std::abs(degreesFromX(*feet) - 10) < 5);
}

TEST_CASE("init.silhouette with fit_from starts the body fit from the file's pose of the frame",
          "[init]") {
  // Walking frames 21 and 24 (both accepted by the initialiser) and a joints.csv that holds frame
  // 21 only: the truth with thighs and shins 10% short. Frame 21's pose keeps the file's leg
  // lengths (the fit turns segments, never stretches them; the initialiser's own are the priors')
  // and its torso's shape (not squared first); frame 24, which the file lacks, gives no pose.
  const test::RenderedFrames capture(rigPreset("he4"));
  const auto walk = builtinMotion("walk", 60, 60);
  const Skeleton& truth = walk.frames[21];
  Skeleton start = truth;
  for (const LimbChain& leg : {kLimbChains[2], kLimbChains[3]}) {
    start.set(leg.b, truth[leg.a] + 0.9 * (truth[leg.b] - truth[leg.a]));
    start.set(leg.c, start[leg.b] + 0.9 * (truth[leg.c] - truth[leg.b]));
  }
  // ... and the left shoulder 4 cm up with its arm: a torso the fit must keep as the file has it.
  for (Joint j : {Joint::LShoulder, Joint::LElbow, Joint::LWrist})
    start.set(j, start[j] + Eigen::Vector3d(0, 0, 0.04));
  {
    JointsCsvWriter file(capture.file("start.csv"));
    file.write(21, start);
    file.close();
  }
  auto stage = builtinStages().create("init.silhouette");
  stage->options().set("every_frame", "true");
  stage->options().set("fit_from", capture.file("start.csv"));
  stage->initialize(capture.context());
  auto run = [&](int f) {
    FrameContext frame = capture.frame(walk.frames[f], f);
    return std::get<PosePayload>(stage->process(frame.cloud(), frame));
  };
  const PosePayload at21 = run(21);
  REQUIRE_FALSE(at21.pose.empty());
  for (Joint j : {Joint::LKnee, Joint::RKnee, Joint::LAnkle, Joint::RAnkle}) {
    CAPTURE(jointName(j));
    CHECK(at21.pose.boneLength(j) == Approx(start.boneLength(j)).margin(1e-6));
  }
  for (const auto& [a, b] :
       {std::make_pair(Joint::LShoulder, Joint::RShoulder),
        std::make_pair(Joint::LShoulder, Joint::RHip),
        std::make_pair(Joint::RShoulder, Joint::LHip), std::make_pair(Joint::Neck, Joint::LHip)})
    CHECK((at21.pose[a] - at21.pose[b]).norm() ==
          Approx((start[a] - start[b]).norm()).margin(1e-6));
  CHECK(run(24).pose.empty());

  // Without the fit there is nothing to start: the option says what it needs.
  auto unfitted = builtinStages().create("init.silhouette");
  unfitted->options().set("fit_body", "false");
  unfitted->options().set("fit_from", capture.file("start.csv"));
  CHECK_THROWS_WITH(unfitted->validate(),
                    Catch::Contains("fit_from") && Catch::Contains("fit_body"));
  // A file that cannot be read is named when the stage is prepared.
  auto missing = builtinStages().create("init.silhouette");
  missing->options().set("fit_from", capture.file("none.csv"));
  CHECK_THROWS_WITH(missing->initialize(capture.context()),
                    Catch::Contains("fit_from") && Catch::Contains("none.csv"));
}

#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "carved_body.h"
#include "scene.h"
#include "voxcap/eval/pose_error.h"
#include "voxcap/init/body_fit.h"
#include "voxcap/init/initializer.h"
#include "voxcap/init/template_init.h"
#include "voxcap/init/region_model.h"
#include "voxcap/init/skeleton2d.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/synth/procedural_body.h"
#include "voxcap/synth/renderer.h"
#include "voxcap/synth/rig_presets.h"

using namespace voxcap;

namespace {

// A neutral standing subject facing the camera (facing -Y towards a camera on -Y).
struct FrontView {
  Camera camera = Camera::lookAt("F", {0, -3.5, 1.0}, {0, 0, 0.95}, 600, 480, 640);
  Skeleton pose;
  cv::Mat mask, labels;
  FrontView() {
    pose = builtinMotion("balance", 1, 60).frames[0];  // the neutral first frame
    // Turn the subject to face -Y (the motion starts facing +X at (0, -1)): rotate about Z, recentre.
    const Eigen::Matrix3d R = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d c = pose[Joint::Pelvis];
    for (int j = 0; j < kNumJoints; ++j) {
      pose.position[j] = R * (pose.position[j] - c) + Eigen::Vector3d(0, 0, c.z());
    }
    BodyRenderer(camera).render(proceduralBody(pose, BodyBuild{}), mask, &labels);
  }
  Eigen::Vector2d px(Joint j) const { return *camera.project(pose[j]); }
};

}  // namespace

TEST_CASE("Step 1: DT, torso PCA and the rectangle-constrained root on a rendered neutral pose", "[init]") {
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

TEST_CASE("Step 1 on the subject's box gives the whole image's distance transform and torso", "[init]") {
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

TEST_CASE("Step 2's pruned search labels every pixel as the full search of Eq. (3) does", "[init]") {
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
  const Region r{{Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 0), Eigen::Vector2d(10, 4), Eigen::Vector2d(0, 4)}, BodyPart::Torso};
  CHECK(signedDistanceToRegion({5, 2}, r) == Approx(-2));
  CHECK(signedDistanceToRegion({5, 0}, r) == Approx(0).margin(1e-12));
  CHECK(signedDistanceToRegion({13, 8}, r) == Approx(5));
}

TEST_CASE("the initial 3D pose of a walking frame is within 90 mm (Eq. 7) with the sides right", "[init]") {
  const Rig rig = rigPreset("he4");
  const Skeleton truth = builtinMotion("combo", 1, 60).frames[0];
  const auto body = proceduralBody(truth, BodyBuild{});
  SilhouetteSet sil;
  for (const Camera& cam : rig.cameras) {
    cv::Mat m;
    BodyRenderer(cam).render(body, m);
    sil.masks.push_back(m);
  }
  test::TempDir dir;
  Initializer init(rig, InitOptions{}, dir.path());
  const InitResult r = init.run(sil);
  REQUIRE(r.ok);
  CHECK(r.height == Approx(1.75).margin(0.05));
  const double err = poseErrorMm(truth, r.pose);
  CAPTURE(err);
  CHECK(err < 90.0);
  // Left and right are the subject's own.
  CHECK((r.pose[Joint::LHip] - truth[Joint::LHip]).norm() < (r.pose[Joint::LHip] - truth[Joint::RHip]).norm());
  CHECK((r.pose[Joint::LWrist] - truth[Joint::LWrist]).norm() < (r.pose[Joint::LWrist] - truth[Joint::RWrist]).norm());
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
  for (Joint j : {Joint::LShoulder, Joint::LElbow, Joint::LWrist}) start.set(j, start[j] - Eigen::Vector3d(0, 0, 0.04));
  for (const auto& [sh, el, wr] : {std::make_tuple(Joint::LShoulder, Joint::LElbow, Joint::LWrist),
                                   std::make_tuple(Joint::RShoulder, Joint::RElbow, Joint::RWrist)}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(15 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
    for (Joint j : {el, wr}) start.set(j, start[sh] + R * (start[j] - start[sh]));
  }
  BodyModel model = BodyModel::fromSkeleton(start);
  Skeleton pose = start;
  REQUIRE(fitBodyToVoxels(cloud, 0.02, pose, model));
  CAPTURE(poseErrorMm(truth, start), poseErrorMm(truth, pose));
  CHECK(poseErrorMm(truth, start) > 35.0);
  // Measured 42 -> 30 mm; 42 -> 23 with the fit's voxel term capped at 5 cm instead of 10, which
  // tracked worse end to end (noisy combo 59 against 47 mm, docs/method.md).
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
    const TemplateInit t = initFromTemplate(cloud, 0.02);
    REQUIRE(t.ok);
    CAPTURE(f, t.reason, poseErrorMm(truth, t.pose));
    CHECK(poseErrorMm(truth, t.pose) < 60.0);
    // Facing: the left shoulder is on the subject's left.
    CHECK((t.pose[Joint::LShoulder] - truth[Joint::LShoulder]).norm() < (t.pose[Joint::LShoulder] - truth[Joint::RShoulder]).norm());
  }
}

#include <catch2/catch.hpp>

#include <cmath>

#include "builtin_stages.h"
#include "carved_body.h"
#include "poses.h"
#include "scene.h"
#include "voxcap/eval/pose_error.h"
#include "voxcap/fitting/silhouette_rays.h"
#include "voxcap/init/detection_init.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/synth/rig_presets.h"

using namespace voxcap;

TEST_CASE("the detection start poses a body the paper's start refuses, facing the right way",
          "[init][detection]") {
  // The procedural body carved in he4, in poses with the limbs by the body; the start is scored
  // against the generator's joints, and its facing against the truth's.
  const Rig rig = rigPreset("he4");
  const test::CarvedBody carver(rig);
  const Skeleton standing = builtinMotion("combo", 120, 60).frames[0];
  const Motion walk = builtinMotion("walk", 60, 60);
  struct Case {
    const char* name;
    Skeleton pose;
    bool upright;  // the length along the body gives the height (a squat's is 10% short)
  };
  const std::vector<Case> cases = {
      {"arms at the sides", test::armsAtSides(standing, 12), true},
      {"feet together", test::feetTogether(standing, 0.14), true},
      {"a squat", test::squat(standing, 0.25), false},
      {"a walk, mid-stride", walk.frames[21], true},
  };
  DetectionInitOptions options;
  options.volume = captureVolume(rig);
  for (const Case& c : cases) {
    const std::vector<cv::Mat> masks = carver.silhouettes(c.pose);
    const DetectionInit start = initFromDetection(carver.carve(c.pose), carver.grid(), options,
                                                  silhouetteRays(rig.cameras, masks));
    CAPTURE(c.name, start.reason);
    REQUIRE(start.ok);
    const double error = poseErrorMm(c.pose, start.pose);
    CAPTURE(error, start.height, start.hypotheses);
    CHECK(error < 60.0);
    CHECK(torsoForward(start.pose).dot(torsoForward(c.pose)) > 0.7);
    if (c.upright) CHECK(start.height == Approx(1.75).margin(0.1));
  }
}

TEST_CASE("a body cut by the carved volume's edge is not taken for a whole one", "[detection]") {
  // The same standing body, the volume's side moved in to cross its middle.
  const Rig rig = rigPreset("he4");
  const test::CarvedBody carver(rig);
  const Skeleton standing = builtinMotion("combo", 120, 60).frames[0];
  const LabelledCloud cloud = carver.carve(standing);
  DetectionInitOptions options;
  options.volume = captureVolume(rig);
  REQUIRE(initFromDetection(cloud, carver.grid(), options).ok);
  options.volume.max.x() = standing[Joint::Pelvis].x();
  LabelledCloud cut;
  for (const VoxelPoint& v : cloud)
    if (v.x <= options.volume.max.x()) cut.push_back(v);
  const DetectionInit start = initFromDetection(cut, carver.grid(), options);
  CHECK_FALSE(start.ok);
  CHECK_THAT(start.reason, Catch::Contains("edge of the carved volume"));
}

TEST_CASE("init.silhouette and track.hierarchical name the start options' valid values",
          "[init][detection]") {
  for (const auto& [type, option] : {std::make_pair("init.silhouette", "start"),
                                     std::make_pair("track.hierarchical", "reinit_start")}) {
    auto stage = builtinStages().create(type);
    stage->options().set(option, "detection");
    CHECK_NOTHROW(stage->validate());
    stage->options().set(option, "ap");
    CAPTURE(type);
    CHECK_THROWS_WITH(stage->validate(),
                      Catch::Contains(option) && Catch::Contains("must be paper or detection"));
  }
}

TEST_CASE("the detection start finds a body turned between two of eight headings",
          "[init][detection]") {
  // The procedural body standing with its arms at its sides, turned about the vertical to halfway
  // between two of eight evenly spaced headings. The round torso's fit hardly turns a start, so
  // with eight the start stays about 22 degrees off; sixteen include the body's own turn, though
  // the fit's cost, nearly flat in the turn, does not always prefer it (at 22.5 degrees here).
  const Rig rig = rigPreset("he4");
  const test::CarvedBody carver(rig);
  const Skeleton standing = test::armsAtSides(builtinMotion("combo", 120, 60).frames[0], 12);
  auto yawOf = [](const Skeleton& s) {
    const Eigen::Vector3d a = s[Joint::LHip] - s[Joint::RHip];
    return std::atan2(a.y(), a.x()) * 180.0 / M_PI;
  };
  int sixteen_near = 0, eight_near = 0;
  for (double degrees : {22.5, 67.5, 112.5}) {
    const Skeleton pose = test::turnedAbout(standing, Eigen::Vector3d::UnitZ(), degrees);
    const std::vector<cv::Mat> masks = carver.silhouettes(pose);
    auto yawError = [&](int headings) {
      DetectionInitOptions options;
      options.volume = captureVolume(rig);
      options.headings = headings;
      const DetectionInit start = initFromDetection(carver.carve(pose), carver.grid(), options,
                                                    silhouetteRays(rig.cameras, masks));
      REQUIRE(start.ok);
      return std::abs(std::remainder(yawOf(start.pose) - yawOf(pose), 360.0));
    };
    const double sixteen = yawError(DetectionInitOptions{}.headings), eight = yawError(8);
    CAPTURE(degrees, sixteen, eight);
    CHECK(eight > 15);  // the blind spot: the start keeps its heading
    sixteen_near += sixteen < 5;
    eight_near += eight < 5;
  }
  CHECK(DetectionInitOptions{}.headings == 16);
  CHECK(sixteen_near >= 2);
  CHECK(eight_near == 0);
}

TEST_CASE("the detection start keeps hanging arms when the trunk's bumps are taken for hands",
          "[init][detection]") {
  // Arms hanging against the procedural body's sides join the trunk in the hull, and shoulders
  // raised above the neck (as a CMU skeleton's sit) stick out of it: the detection takes them for
  // the hands. Reaching for them would fold the arms up; the start scores the template's hanging
  // arms too. Each elbow and wrist is scored against the generator's joints.
  const Rig rig = rigPreset("he4");
  const test::CarvedBody carver(rig);
  const Skeleton standing = builtinMotion("combo", 120, 60).frames[0];
  DetectionInitOptions options;
  options.volume = captureVolume(rig);
  for (double raised : {0.08, 0.09}) {
    Skeleton shrugged = standing;
    for (Joint j : {Joint::LShoulder, Joint::RShoulder})
      shrugged.set(j, shrugged[j] + raised * Eigen::Vector3d::UnitZ());
    const Skeleton pose = test::armsAtSides(shrugged, 6);
    const std::vector<cv::Mat> masks = carver.silhouettes(pose);
    const DetectionInit start = initFromDetection(carver.carve(pose), carver.grid(), options,
                                                  silhouetteRays(rig.cameras, masks));
    CAPTURE(raised, start.reason);
    REQUIRE(start.ok);
    // The case this is about: a "hand" found level with the shoulders.
    const Extremity* hand = start.detection.first(ExtremityKind::Hand);
    REQUIRE(hand);
    CHECK(hand->joint.z() > pose[Joint::LElbow].z());
    for (Joint j : {Joint::LWrist, Joint::RWrist, Joint::LElbow, Joint::RElbow}) {
      CAPTURE(jointName(j));
      CHECK((start.pose[j] - pose[j]).norm() < 0.08);
    }
    CHECK(poseErrorMm(pose, start.pose) < 60.0);
  }
}

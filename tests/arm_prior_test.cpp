// The arms' pose prior (fitting/arm_prior.h): the arm features, the database's nearest-pose
// distance and its file, and the capped term it adds to the articulated fit's cost.
#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>

#include "poses.h"
#include "scene.h"
#include "voxcap/core/error.h"
#include "voxcap/fitting/arm_prior.h"
#include "voxcap/fitting/articulated_fit.h"
#include "voxcap/fitting/distance_field.h"
#include "voxcap/motion/procedural_motion.h"

using namespace voxcap;

namespace {

// A body facing +x (its left +y, up +z): the left upper arm hangs, its forearm points ahead; the
// right upper arm points out to the right, its forearm up.
Skeleton handPose() {
  Skeleton s;
  s.set(Joint::Pelvis, {0, 0, 1.0});
  s.set(Joint::Neck, {0, 0, 1.5});
  s.set(Joint::Head, {0, 0, 1.7});
  s.set(Joint::LShoulder, {0, 0.2, 1.45});
  s.set(Joint::RShoulder, {0, -0.2, 1.45});
  s.set(Joint::LElbow, {0, 0.2, 1.15});
  s.set(Joint::LWrist, {0.25, 0.2, 1.15});
  s.set(Joint::RElbow, {0, -0.5, 1.45});
  s.set(Joint::RWrist, {0, -0.5, 1.7});
  s.set(Joint::LHip, {0, 0.1, 1.0});
  s.set(Joint::RHip, {0, -0.1, 1.0});
  s.set(Joint::LKnee, {0, 0.1, 0.55});
  s.set(Joint::RKnee, {0, -0.1, 0.55});
  s.set(Joint::LAnkle, {0, 0.1, 0.1});
  s.set(Joint::RAnkle, {0, -0.1, 0.1});
  return s;
}

// handPose with the left arm held straight out ahead at the shoulder's height.
Skeleton reachingPose() {
  Skeleton s = handPose();
  s.set(Joint::LElbow, {0.3, 0.2, 1.45});
  s.set(Joint::LWrist, {0.55, 0.2, 1.45});
  return s;
}

ArmFeature feature(float a, float b, float c, float d, float e, float f) {
  ArmFeature out;
  out << a, b, c, d, e, f;
  return out;
}

// `pose` with the left forearm turned `degrees` about `axis` through the elbow.
Skeleton forearmTurned(Skeleton pose, const Eigen::Vector3d& axis, double degrees) {
  const Eigen::Vector3d elbow = pose[Joint::LElbow];
  const Eigen::AngleAxisd turn(degrees * M_PI / 180, axis.normalized());
  pose.set(Joint::LWrist, elbow + turn * (pose[Joint::LWrist] - elbow));
  return pose;
}

}  // namespace

TEST_CASE("an arm's feature is its bones' directions in the torso's frame, the right arm mirrored",
          "[tracking]") {
  const auto f = armFeatures(handPose());
  CAPTURE(f[0].transpose(), f[1].transpose());
  // (left, forward, up) of the upper arm, then of the forearm.
  CHECK((f[0] - feature(0, 0, -1, 0, 1, 0)).norm() < 1e-6);
  // The right arm points out to its own side: mirrored, that reads as a left arm pointing left.
  CHECK((f[1] - feature(1, 0, 0, 0, 0, 1)).norm() < 1e-6);
  Skeleton partial = handPose();
  partial.valid[idx(Joint::RWrist)] = false;
  CHECK(armFeatures(partial)[0].allFinite());
  CHECK_FALSE(armFeatures(partial)[1].allFinite());
}

TEST_CASE("the prior's distance is to the nearest arm pose it holds, near repeats thinned out",
          "[tracking]") {
  const Skeleton a = handPose();
  const Skeleton b = forearmTurned(a, Eigen::Vector3d::UnitZ(), 90);  // the forearm turned left
  Skeleton nearly_a = forearmTurned(a, Eigen::Vector3d::UnitZ(), 1);
  const ArmPosePrior prior = ArmPosePrior::fromPoses({a, a, nearly_a, b}, 0.05);
  // a's two arms, and b's left forearm (b's right arm is a's): the repeats and the 1-degree turn
  // are within the spacing.
  CHECK(prior.size() == 3);
  const auto fa = armFeatures(a), fb = armFeatures(b);
  CHECK(prior.distance(fa[0]) == Approx(0).margin(1e-6));
  CHECK(prior.distance(fb[0]) == Approx(0).margin(1e-6));
  // Halfway between a's and b's left forearms (45 degrees from each): the nearer of the two.
  const auto half = armFeatures(forearmTurned(a, Eigen::Vector3d::UnitZ(), 45))[0];
  CHECK(prior.distance(half) == Approx((half - fa[0]).norm()).epsilon(1e-5));
  CHECK(prior.distance(half) == Approx(2 * std::sin(M_PI / 8)).epsilon(1e-5));
}

TEST_CASE("the prior's file reads back what was written, and a bad row is named by its line",
          "[tracking][io]") {
  const test::TempDir dir("arm_prior");
  const std::vector<Skeleton> poses = builtinMotion("gestures", 60, 60).frames;
  const ArmPosePrior prior = ArmPosePrior::fromPoses(poses, 0.05);
  REQUIRE(prior.size() > 10);
  prior.write(dir.file("prior.csv"));
  const ArmPosePrior back = ArmPosePrior::read(dir.file("prior.csv"));
  CHECK(back.size() == prior.size());
  const ArmFeature query = armFeatures(builtinMotion("walk", 60, 60).frames[7])[0];
  CHECK(back.distance(query) == Approx(prior.distance(query)).margin(1e-3));

  auto fails = [&](const std::string& text, const std::string& message) {
    std::ofstream(dir.file("bad.csv")) << text;
    CHECK_THROWS_WITH(ArmPosePrior::read(dir.file("bad.csv")),
                      Catch::Contains(dir.file("bad.csv")) && Catch::Contains(message));
  };
  const std::string header = "upper_left,upper_forward,upper_up,fore_left,fore_forward,fore_up\n";
  fails("x,y\n0,0,-1,0,1,0\n", "the first line must be the header");
  fails(header + "0,0,-1,0,1,0\n0,0,-1,0,1\n", "line 3: 5 values, expected 6");
  fails(header + "0,0,-1,0,one,0\n", "line 2: not a number");
  fails(header + "0,0,-0.5,0,1,0\n", "line 2: the upper arm's and the forearm's directions must");
  fails(header, "holds no arm poses");
  CHECK_THROWS_WITH(ArmPosePrior::read(dir.file("none.csv")), Catch::Contains("cannot open"));
}

TEST_CASE("in the fit's cost, an arm the prior holds costs nothing, one beyond its reach the cap",
          "[tracking]") {
  const Skeleton truth = reachingPose();
  const BodyModel model = BodyModel::fromSkeleton(truth);
  const auto voxels = test::modelVoxels(model, truth);
  const DistanceField field(voxels, test::gridOf(voxels));
  ArticulatedFitOptions with;
  with.arm_prior = std::make_shared<ArmPosePrior>(ArmPosePrior::fromPoses({truth}, 0.05));
  with.arm_prior_weight = 1e-3;
  const ArticulatedFitOptions without;
  auto priorPart = [&](const Skeleton& pose) {
    return articulatedCost(voxels, field, model, pose, with) -
           articulatedCost(voxels, field, model, pose, without);
  };
  CHECK(priorPart(truth) == Approx(0).margin(1e-12));
  // The left forearm turned 90 degrees about the body's up, to point left: 1.41 from the held pose.
  const Skeleton far = forearmTurned(truth, Eigen::Vector3d::UnitZ(), 90);
  const double cap = with.arm_prior_reach;
  CHECK(priorPart(far) == Approx(with.arm_prior_weight * cap * cap).epsilon(1e-6));
  // Turned 10 degrees: inside the reach, the cost is the distance's square.
  const Skeleton near = forearmTurned(truth, Eigen::Vector3d::UnitZ(), 10);
  const double d = (armFeatures(near)[0] - armFeatures(truth)[0]).norm();
  REQUIRE(d < cap);
  CHECK(priorPart(near) == Approx(with.arm_prior_weight * d * d).epsilon(1e-4));
}

TEST_CASE("where the data leave a forearm free, the prior brings it back to the pose it holds",
          "[tracking]") {
  // The volume ends just past the left elbow of an arm held out ahead: no voxel tells where the
  // forearm is, and outside the volume its model points are not charged. Only the prior places it.
  const Skeleton truth = reachingPose();
  const BodyModel model = BodyModel::fromSkeleton(truth);
  const double edge = truth[Joint::LElbow].x() + 0.02;
  Box3d volume{Eigen::Vector3d::Constant(-10), Eigen::Vector3d::Constant(10)};
  volume.max.x() = edge;
  std::vector<Eigen::Vector3f> voxels;
  for (const auto& v : test::modelVoxels(model, truth))
    if (v.x() <= edge) voxels.push_back(v);
  const DistanceField field(voxels, test::gridOf(voxels));
  const Skeleton start = forearmTurned(truth, Eigen::Vector3d::UnitZ(), 12);
  auto wristError = [&](bool prior) {
    ArticulatedFitOptions o;
    o.iterations = 15;
    o.volume = volume;
    if (prior) {
      o.arm_prior = std::make_shared<ArmPosePrior>(ArmPosePrior::fromPoses({truth}, 0.05));
      o.arm_prior_weight = 1e-3;
    }
    Skeleton pose = start;
    fitArticulated(voxels, field, model, pose, o);
    return (pose[Joint::LWrist] - truth[Joint::LWrist]).norm();
  };
  const double before = (start[Joint::LWrist] - truth[Joint::LWrist]).norm();
  CAPTURE(before, wristError(false), wristError(true));
  CHECK(wristError(true) < 0.3 * before);
  CHECK(wristError(false) > 0.7 * before);
}

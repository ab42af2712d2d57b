#include <catch2/catch.hpp>

#include "voxcap/core/skeleton.h"

using namespace voxcap;

TEST_CASE("joint names are those of the dataset spec and round-trip", "[skeleton]") {
  const char* spec[kNumJoints] = {"head",    "neck",    "pelvis",  "l_shoulder", "r_shoulder",
                                  "l_elbow", "r_elbow", "l_wrist", "r_wrist",    "l_hip",
                                  "r_hip",   "l_knee",  "r_knee",  "l_ankle",    "r_ankle"};
  for (int i = 0; i < kNumJoints; ++i) {
    CHECK(std::string(jointName(static_cast<Joint>(i))) == spec[i]);
    CHECK(jointFromName(spec[i]) == static_cast<Joint>(i));
  }
  CHECK_FALSE(jointFromName("l_toe").has_value());
}

TEST_CASE("every joint reaches the pelvis through its parents", "[skeleton]") {
  for (int i = 0; i < kNumJoints; ++i) {
    Joint j = static_cast<Joint>(i);
    int steps = 0;
    while (j != Joint::Pelvis && steps < kNumJoints) j = jointParent(j), ++steps;
    CHECK(j == Joint::Pelvis);
  }
  CHECK(jointParent(Joint::LWrist) == Joint::LElbow);
  CHECK(jointParent(Joint::RKnee) == Joint::RHip);
  CHECK(jointParent(Joint::Head) == Joint::Neck);
}

TEST_CASE("mirror swaps sides and keeps centre joints", "[skeleton]") {
  CHECK(jointMirror(Joint::LKnee) == Joint::RKnee);
  CHECK(jointMirror(Joint::RShoulder) == Joint::LShoulder);
  CHECK(jointMirror(Joint::Neck) == Joint::Neck);
  CHECK(isLeft(Joint::LAnkle));
  CHECK_FALSE(isLeft(Joint::RAnkle));
  CHECK_FALSE(isLeft(Joint::Head));
}

TEST_CASE("bone length needs both ends", "[skeleton]") {
  Skeleton s;
  CHECK(s.empty());
  s.set(Joint::LHip, {0.1, 0, 0.9});
  CHECK(s.boneLength(Joint::LKnee) == 0.0);
  s.set(Joint::LKnee, {0.1, 0.03, 0.5});
  CHECK(s.boneLength(Joint::LKnee) == Approx(std::sqrt(0.03 * 0.03 + 0.4 * 0.4)));
  CHECK_FALSE(s.complete());
}

TEST_CASE("the torso's left and forward follow the shoulders and hips, square to the torso",
          "[skeleton]") {
  // Facing +y with its left towards -x, the torso leaning 30 degrees forwards, the shoulders turned
  // 20 degrees against the hips (the mean of the two lines is what counts), the left hip lower: the
  // sum of the two lines is not square to the torso until made so.
  const double lean = 30.0 * M_PI / 180, turn = 20.0 * M_PI / 180;
  const Eigen::Vector3d pelvis(0.3, -0.2, 0.9), axis(0, std::sin(lean), std::cos(lean));
  Skeleton s;
  s.set(Joint::Pelvis, pelvis);
  s.set(Joint::Neck, pelvis + 0.5 * axis);
  s.set(Joint::LHip, pelvis + Eigen::Vector3d(-0.09, 0, -0.03));
  s.set(Joint::RHip, pelvis + Eigen::Vector3d(0.09, 0, 0.03));
  const Eigen::Vector3d shoulders = Eigen::AngleAxisd(turn, axis) * Eigen::Vector3d(-0.18, 0, 0);
  s.set(Joint::LShoulder, s[Joint::Neck] + shoulders);
  s.set(Joint::RShoulder, s[Joint::Neck] - shoulders);

  const Eigen::Vector3d left = torsoLeft(s), forward = torsoForward(s);
  CHECK(left.norm() == Approx(1.0));
  CHECK(forward.norm() == Approx(1.0));
  CHECK(std::abs(left.dot(axis)) < 1e-9);
  CHECK(std::abs(forward.dot(axis)) < 1e-9);
  // Between the hips' line (-x) and the shoulders' (turned 20 degrees about the axis).
  const double from_hips = std::acos(left.dot(-Eigen::Vector3d::UnitX())) * 180 / M_PI;
  CHECK(from_hips > 5.0);
  CHECK(from_hips < 15.0);
  // Forward is left x up: the way the body faces, here towards +y and tipped down with the lean.
  CHECK(forward.y() > 0.8);
  CHECK(forward.z() < -0.3);

  // Mirrored (left and right swapped), both turn round.
  Skeleton m = s;
  for (Joint j : {Joint::LHip, Joint::LShoulder})
    m.set(j, s[jointMirror(j)]), m.set(jointMirror(j), s[j]);
  CHECK(torsoLeft(m).dot(left) == Approx(-1.0));
  CHECK(torsoForward(m).dot(forward) == Approx(-1.0));
}

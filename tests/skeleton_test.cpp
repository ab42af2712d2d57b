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

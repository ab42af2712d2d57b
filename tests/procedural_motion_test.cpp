#include <catch2/catch.hpp>
#include <cmath>

#include "voxcap/core/error.h"
#include "voxcap/motion/procedural_motion.h"

using namespace voxcap;

TEST_CASE("forward kinematics: a neutral pose stands upright with the left side on the left",
          "[procedural_motion]") {
  const BodyDimensions b = BodyDimensions::fromHeight(1.75);
  KinematicPose p;
  p.heading = 0;  // facing +X, so the subject's left is +Y
  p.pelvis.z() = b.pelvis_height;
  const Skeleton s = forwardKinematics(b, p);
  CHECK(s.complete());
  CHECK(s[Joint::LShoulder].y() > s[Joint::RShoulder].y());
  CHECK(s[Joint::LHip].y() > 0);
  CHECK(s[Joint::Head].z() == Approx(0.93 * 1.75).margin(0.03));
  CHECK(s[Joint::LAnkle].z() == Approx(0.049 * 1.75).margin(0.01));
  CHECK(s.boneLength(Joint::LKnee) == Approx(b.thigh));
  // Abduction 90 degrees puts the arm out sideways, flexion 90 forwards.
  p.shoulder_abd[0] = M_PI / 2;
  p.shoulder_flex[1] = M_PI / 2;
  const Skeleton t = forwardKinematics(b, p);
  CHECK(t[Joint::LElbow].y() - t[Joint::LShoulder].y() == Approx(b.upper_arm).margin(1e-9));
  CHECK(t[Joint::RElbow].x() - t[Joint::RShoulder].x() == Approx(b.upper_arm).margin(1e-9));
  // Knees bend backwards.
  p.knee[0] = M_PI / 2;
  CHECK(forwardKinematics(b, p)[Joint::LAnkle].x() <
        forwardKinematics(b, p)[Joint::LKnee].x() - 0.3);
}

TEST_CASE("built-in motions start neutral, keep bone lengths and stay in the capture area",
          "[procedural_motion]") {
  for (const std::string& name : builtinMotionNames()) {
    INFO(name);
    const Motion m = builtinMotion(name, 600, 60);
    REQUIRE(m.frameCount() == 600);
    const Skeleton& s0 = m.frames[0];
    // Neutral start: wrists away from the hips, feet apart.
    CHECK((s0[Joint::LWrist] - s0[Joint::LHip]).norm() > 0.2);
    CHECK((s0[Joint::LAnkle] - s0[Joint::RAnkle]).norm() > 0.15);
    for (const Skeleton& s : m.frames) {
      CHECK(s.boneLength(Joint::RKnee) == Approx(s0.boneLength(Joint::RKnee)));
      CHECK(s.boneLength(Joint::LWrist) == Approx(s0.boneLength(Joint::LWrist)));
      CHECK(std::fabs(s[Joint::Pelvis].x()) < 1.3);
      CHECK(std::fabs(s[Joint::Pelvis].y()) < 1.3);
      CHECK(std::min(s[Joint::LAnkle].z(), s[Joint::RAnkle].z()) > 0.03);
    }
  }
  CHECK_THROWS_WITH(builtinMotion("dance", 10, 60),
                    Catch::Contains("valid: walk, jog, balance, gestures, combo"));
}

TEST_CASE("walk moves at walking speed with the left side on the left of travel",
          "[procedural_motion]") {
  const Motion m = builtinMotion("walk", 300, 60);
  const double path =
      (m.frames[299][Joint::Pelvis] - m.frames[100][Joint::Pelvis]).head<2>().norm();
  CHECK(path > 1.0);
  for (int f = 60; f < 290; f += 10) {
    const Eigen::Vector3d v = m.frames[f + 5][Joint::Pelvis] - m.frames[f - 5][Joint::Pelvis];
    const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(v);
    CHECK((m.frames[f][Joint::LHip] - m.frames[f][Joint::RHip]).dot(left) > 0);
  }
}

TEST_CASE("balance stands on one leg, then the other", "[procedural_motion]") {
  const Motion m = builtinMotion("balance", 600, 60);
  const Skeleton& first = m.frames[170];
  const Skeleton& second = m.frames[440];
  CHECK(first[Joint::RAnkle].z() - first[Joint::LAnkle].z() > 0.2);
  CHECK(second[Joint::LAnkle].z() - second[Joint::RAnkle].z() > 0.2);
}

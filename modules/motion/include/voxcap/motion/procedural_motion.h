#pragma once
// Built-in motions written by the project, so the demo and the tests need no external data:
// walk, jog, balance (one leg, then the other), gestures (arm raises and reaches) and combo (walk,
// jog, balance, like HumanEva-II's Combo), each starting from a neutral standing pose. They drive a
// small kinematic model (joint angles -> 15 joints) whose proportions follow the subject's height.

#include <string>
#include <vector>

#include "voxcap/motion/motion.h"

namespace voxcap {

// Segment lengths from standing height (anthropometric ratios, Drillis & Contini).
struct BodyDimensions {
  double height = 1.75;
  double pelvis_height, hip_half_width, thigh, shank;
  double spine, neck_to_head, shoulder_half_width, shoulder_drop, upper_arm, forearm;
  static BodyDimensions fromHeight(double height);
};

// Angles in radians; index 0 is the subject's left side, 1 the right.
struct KinematicPose {
  Eigen::Vector3d pelvis = Eigen::Vector3d(0, 0, 0.93);
  double heading = -M_PI / 2;  // facing direction in the floor plane, from +X towards +Y
  double lean = 0.0;           // torso pitch forward
  double side_lean = 0.0;      // torso roll towards the left
  double hip_flex[2] = {0, 0}, hip_abd[2] = {0, 0}, knee[2] = {0, 0};
  double shoulder_flex[2] = {0, 0}, shoulder_abd[2] = {0, 0}, elbow[2] = {0, 0};
};

Skeleton forwardKinematics(const BodyDimensions& body, const KinematicPose& pose);

const std::vector<std::string>& builtinMotionNames();
// `frames` frames of motion `name` at `fps`; throws voxcap::Error naming the valid motions.
Motion builtinMotion(const std::string& name, int frames, double fps, double height = 1.75);

}  // namespace voxcap

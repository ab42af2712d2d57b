#pragma once
// Paper Sec. 3.3: the initial 3D pose from labelled voxels.
//  - junction voxels between adjacent parts (f(x,y,z) differs between 26-neighbours) give the inner
//    joints: neck (head/torso), shoulders, elbows, hips, knees;
//  - the ends (head centre, wrists, ankles) come from the remaining voxels and prior lengths;
//  - the rigid-body constraints: left and right bone lengths made equal, lengths kept inside
//    anthropometric ranges (fractions of the subject's height), joints rebuilt along the same
//    directions;
//  - the subject's own body model: cylinder lengths from the skeleton, radii from the voxels.
// Before that, which labelled side is the subject's left is decided in 3D (sides.h).

#include <Eigen/Core>
#include <string>
#include <utility>

#include "voxcap/core/body_model.h"
#include "voxcap/core/voxel_point.h"

namespace voxcap {

struct Pose3d {
  bool ok = false;
  std::string reason;
  Skeleton pose;
  BodyModel model;
};

// What makes `pose` implausible for a subject standing, as the paper's initialisation needs, in words;
// empty if nothing: head, neck and pelvis stacked upright, the knees below the pelvis and a knee's
// breadth apart, a foot near the floor (z = 0), each shin within 60 degrees of straight down.
// `height`: the subject's, metres.
std::string standingPoseProblem(const Skeleton& pose, double height);

// For a pose fitted to the voxels (body_fit.h): standingPoseProblem's, and the knees not both bent
// backwards (the more forward one over 0.05 H behind its hip-ankle line: a pose facing the wrong
// way, its sides mirrored).
std::string fittedPoseProblem(const Skeleton& pose, double height);

// Needs a cloud whose labels already follow the subject's sides. Refuses a result that
// standingPoseProblem faults, or whose head is not at the top of the voxels.
Pose3d poseFromLabelledVoxels(const LabelledCloud& cloud, double voxel_size, double height);

// Anthropometric limits (fraction of height) of the bone ending at joint j; for shoulders and hips,
// half their spacing; {0, 0} for the pelvis.
std::pair<double, double> boneLengthRange(Joint j);

}  // namespace voxcap

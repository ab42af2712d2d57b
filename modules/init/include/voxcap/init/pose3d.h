#pragma once
// Paper Sec. 3.3: the initial 3D pose from labelled voxels.
//  - junction voxels between adjacent parts (f(x,y,z) differs between 26-neighbours) give the inner
//    joints: neck (head/torso), shoulders, elbows, hips, knees;
//  - the ends (head centre, wrists, ankles) come from the remaining voxels and prior lengths;
//  - the rigid-body constraints: left and right bone lengths made equal, lengths kept inside
//    anthropometric ranges (fractions of the subject's height), joints rebuilt along the same
//    directions;
//  - the subject's own body model: cylinder lengths from the skeleton, radii from the voxels.
// Before that, which labelled side is the subject's left is decided in 3D: the feet point forwards
// (foot voxels lie ahead of the shins), and the left is up x forward.

#include <Eigen/Core>
#include <string>

#include "voxcap/core/body_model.h"
#include "voxcap/core/voxel_point.h"

namespace voxcap {

struct Pose3d {
  bool ok = false;
  std::string reason;
  Skeleton pose;
  BodyModel model;
  bool sides_swapped = false;
};

// The subject's facing direction (unit, horizontal) from the feet; `fallback` when the feet do not
// tell (flat or missing).
Eigen::Vector3d facingFromFeet(const LabelledCloud& cloud, double height, const Eigen::Vector3d& fallback);

// Swaps left/right part labels in `cloud` where the labelled left side lies on the subject's right.
bool resolveSides(LabelledCloud& cloud, const Eigen::Vector3d& facing);

// Needs a cloud whose labels already follow the subject's sides.
Pose3d poseFromLabelledVoxels(const LabelledCloud& cloud, double voxel_size, double height);

// Anthropometric limits (fraction of height) of the bone ending at joint j; for shoulders and hips,
// half their spacing; {0, 0} for the pelvis.
std::pair<double, double> boneLengthRange(Joint j);

}  // namespace voxcap

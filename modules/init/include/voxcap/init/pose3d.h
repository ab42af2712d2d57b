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
#include "voxcap/core/voxel_grid.h"
#include "voxcap/init/init_checks.h"

namespace voxcap {

struct Pose3d {
  bool ok = false;
  std::string reason;
  InitCheck check = InitCheck::PaperSteps;  // which check refused it, when a standing check did
  Skeleton pose;
  BodyModel model;
};

// Needs a cloud whose labels already follow the subject's sides. Refuses a result that the standing
// checks refuse (init_checks.h), or whose head is not at the top of the voxels.
Pose3d poseFromLabelledVoxels(const LabelledCloud& cloud, const VoxelGrid& grid, double height,
                              const InitCheckLimits& limits = {});

// Anthropometric limits (fraction of height) of the bone ending at joint j; for shoulders and hips,
// half their spacing; {0, 0} for the pelvis.
std::pair<double, double> boneLengthRange(Joint j);

}  // namespace voxcap

#pragma once
// Joint limits (paper Sec. 4.3: "under joint constraints"; the paper does not say which): knees and
// elbows bend one way, so that a limb fitted to its voxels does not flip.
//  - Knees: the shank may not swing to the front of the thigh's line, in the plane the knee bends
//    in, whose axis is the hips' left-right: hyper-extension is (thigh x shank) . left < 0. Set
//    against the body's forward direction instead, the rule turned over whenever the thigh rose
//    above the horizontal (a deep lunge).
//  - Elbows: the forearm may not bend behind the upper arm's line while the upper arm hangs down.
// A limb over the limit is straightened to it, keeping its length and its sideways component.

#include <Eigen/Core>

#include "voxcap/core/skeleton.h"

namespace voxcap {

// `left`: the torso's left direction (unit); the hips' own left-right is used for the knees when
// the hips are apart.
void applyJointLimits(Skeleton& pose, const Eigen::Vector3d& left);

}  // namespace voxcap

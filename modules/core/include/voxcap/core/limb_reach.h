#pragma once
// Two-bone inverse kinematics: a limb chain turned to reach a target with its bone lengths kept.

#include "voxcap/core/body_model.h"

namespace voxcap {

// The middle joint of a two-bone chain from `root` (lengths `upper`, `lower`) towards `target`,
// bent towards `bend`; the chain straight along the way to it when the target lies out of reach.
Eigen::Vector3d middleJoint(const Eigen::Vector3d& root, const Eigen::Vector3d& target,
                            double upper, double lower, const Eigen::Vector3d& bend);

// `pose`'s limb chain moved so that its end reaches `target` (or points at it, out of reach),
// bent towards `bend`; the chain's root and bone lengths are kept.
void reachFor(Skeleton& pose, const LimbChain& chain, const Eigen::Vector3d& target,
              const Eigen::Vector3d& bend);

}  // namespace voxcap

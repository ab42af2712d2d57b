#pragma once
// Test support: poses the paper's Sec. 3 start refuses, made from a standing skeleton with its bone
// lengths kept, for the detection and the detection start: arms hanging at the sides, feet
// together, a squat.

#include <Eigen/Core>
#include <vector>

#include "voxcap/core/skeleton.h"

namespace voxcap::test {

// Both arms hanging straight down from the shoulders, `degrees` out to the side.
Skeleton armsAtSides(Skeleton s, double degrees);
// Feet `apart` metres (ankle to ankle) under the hips, the knees bent or straightened to reach
// them.
Skeleton feetTogether(Skeleton s, double apart);
// The body lowered by `drop` metres over feet that stay, the knees bending forwards, the arms held
// out in front. (Hands hanging against the knees join them in the hull: no detection from the
// volume alone can tell them apart there.)
Skeleton squat(Skeleton s, double drop);
// The whole body turned `degrees` about `axis` (unit) through its pelvis.
Skeleton turnedAbout(const Skeleton& s, const Eigen::Vector3d& axis, double degrees);
// Of `frames`, the one with the most bent knee; `degrees`: that knee's bend.
Skeleton mostBentKnee(const std::vector<Skeleton>& frames, double* degrees = nullptr);

}  // namespace voxcap::test

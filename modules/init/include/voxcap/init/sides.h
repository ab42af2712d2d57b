#pragma once
// Which labelled side is the subject's left, decided in 3D before the initial pose (ours, between
// the paper's Sec. 3.2 and 3.3), for the arms, the legs and the shins apart: the feet point
// forwards (each foot's farthest voxel from the shin lies ahead), and the left is up x forward.
// Apart, because one view's image sides need not agree for them: seen at an angle, a walker's
// front leg and front arm are on opposite sides of the body, and its legs cross in depth. Also the
// subject's left-right axis for the body fit (body_fit.h): across the feet, or the chest's.

#include <Eigen/Core>
#include <optional>

#include "voxcap/core/body_model.h"
#include "voxcap/core/voxel_grid.h"

namespace voxcap {

// The subject's facing direction (unit, horizontal) from the labelled feet; `fallback` when the
// feet do not tell (flat or missing); none when they contradict each other, pointing opposite ways
// (the foot voxels of one leg took in the other foot, or the visual hull's phantom volume between
// them). Coarse: each toe is the labelled foot's voxel farthest from its shin, and the one view's
// labels and the phantom volume between the feet can turn it by 45 degrees. Enough to tell which
// way is forward; feetPointing gives the way.
std::optional<Eigen::Vector3d> facingFromFeet(const LabelledCloud& cloud, double height,
                                              const Eigen::Vector3d& fallback);

// The direction the feet point (unit, horizontal, towards the toes), labels aside: the two
// largest 26-connected islands of the voxels within 0.035 H of the lowest that have a foot's shape
// (1.3 times as long as wide, at least 8 voxels) and a shin above (voxels 0.06-0.09 H up, within
// 12 cm of the island's centre), each along its long axis, pointing away from its shin, weighted
// by how long it is for its width. None when no foot is seen so, or when two point opposite ways.
// `voxel_size`: the voxels' grid, metres.
std::optional<Eigen::Vector3d> feetPointing(const LabelledCloud& cloud, const VoxelGrid& grid,
                                            double height);

// Which left/right pairs a side swap applies to: the arms (upper and lower), the thighs, the shins.
struct LimbSides {
  bool arms = false, thighs = false, shins = false;
};

// The part on the other side (LUpperArm <-> RUpperArm) if it belongs to a pair in `which`, else
// `p`.
BodyPart mirrorPart(BodyPart p, LimbSides which);

// How far (metres) the labelled-left segments lie to the subject's left of the labelled-right ones,
// seen facing `facing`: the arms (upper and lower), the legs (thighs and shins), the shins alone.
struct SideVotes {
  double arms = 0, legs = 0, shins = 0;
};
SideVotes sideVotes(const LabelledCloud& cloud, const Eigen::Vector3d& facing);

// Swaps left/right labels in `cloud` where the labelled left lies on the subject's right
// (sideVotes): the arms as one (upper and lower), the thighs with the legs as one, the shins on
// their own; says which. `after`, if given, gets the votes of the labels as swapped (what
// sideVotes would give on the result, without its second pass over the voxels).
LimbSides resolveSides(LabelledCloud& cloud, const Eigen::Vector3d& facing,
                       SideVotes* after = nullptr);

// The chest's widest horizontal direction (unit, sign free), from the voxels around the torso axis
// between `pose`'s pelvis and neck: the subject's left-right axis. None with too few of them.
std::optional<Eigen::Vector3d> chestAcross(const LabelledCloud& cloud, const Skeleton& pose);

// The subject's left-right axis for the body fit (unit, horizontal, sign free: InitResult::across):
// across the feet (feetPointing), however far `pose`'s shoulder and hip line lies from it; else the
// chest's widest direction (chestAcross) where it lies within 45 degrees of that line; else none.
std::optional<Eigen::Vector3d> bodyFitAcross(const LabelledCloud& cloud, const VoxelGrid& grid,
                                             double height, const Skeleton& pose);

}  // namespace voxcap

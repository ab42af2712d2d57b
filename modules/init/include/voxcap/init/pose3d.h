#pragma once
// Paper Sec. 3.3: the initial 3D pose from labelled voxels.
//  - junction voxels between adjacent parts (f(x,y,z) differs between 26-neighbours) give the inner
//    joints: neck (head/torso), shoulders, elbows, hips, knees;
//  - the ends (head centre, wrists, ankles) come from the remaining voxels and prior lengths;
//  - the rigid-body constraints: left and right bone lengths made equal, lengths kept inside
//    anthropometric ranges (fractions of the subject's height), joints rebuilt along the same
//    directions;
//  - the subject's own body model: cylinder lengths from the skeleton, radii from the voxels.
// Before that, which labelled side is the subject's left is decided in 3D, for the arms, the legs
// and the shins apart: the feet point forwards (each foot's farthest voxel from the shin lies
// ahead), and the left is up x forward. Apart, because one view's image sides need not agree for
// them: seen at an angle, a walker's front leg and front arm are on opposite sides of the body,
// and its legs cross in depth.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "voxcap/core/body_model.h"
#include "voxcap/core/voxel_point.h"

namespace voxcap {

struct Pose3d {
  bool ok = false;
  std::string reason;
  Skeleton pose;
  BodyModel model;
};

// The subject's facing direction (unit, horizontal) from the feet; `fallback` when the feet do not
// tell (flat or missing); none when they contradict each other, pointing opposite ways (the foot
// voxels of one leg took in the other foot, or the visual hull's phantom volume between them).
std::optional<Eigen::Vector3d> facingFromFeet(const LabelledCloud& cloud, double height, const Eigen::Vector3d& fallback);

// Which left/right pairs a side swap applies to: the arms (upper and lower), the thighs, the shins.
struct LimbSides {
  bool arms = false, thighs = false, shins = false;
};

// The part on the other side (LUpperArm <-> RUpperArm) if it belongs to a pair in `which`, else `p`.
BodyPart mirrorPart(BodyPart p, LimbSides which);

// How far (metres) the labelled-left segments lie to the subject's left of the labelled-right ones,
// seen facing `facing`: the arms (upper and lower), the legs (thighs and shins), the shins alone.
struct SideVotes {
  double arms = 0, legs = 0, shins = 0;
};
SideVotes sideVotes(const LabelledCloud& cloud, const Eigen::Vector3d& facing);

// Swaps left/right labels in `cloud` where the labelled left lies on the subject's right
// (sideVotes): the arms as one (upper and lower), the thighs with the legs as one, the shins on
// their own; says which.
LimbSides resolveSides(LabelledCloud& cloud, const Eigen::Vector3d& facing);

// The chest's widest horizontal direction (unit, sign free), from the voxels around the torso axis
// between `pose`'s pelvis and neck: the subject's left-right axis. None with too few of them.
std::optional<Eigen::Vector3d> chestAcross(const LabelledCloud& cloud, const Skeleton& pose);

// What makes `pose` implausible for a subject standing, as the paper's initialisation needs, in words;
// empty if nothing: head, neck and pelvis stacked upright, the knees below the pelvis and a knee's
// breadth apart, a foot near the floor (z = 0), each shin within 60 degrees of straight down.
// `height`: the subject's, metres.
std::string standingPoseProblem(const Skeleton& pose, double height);

// Needs a cloud whose labels already follow the subject's sides. Refuses a result that
// standingPoseProblem faults, or whose head is not at the top of the voxels.
Pose3d poseFromLabelledVoxels(const LabelledCloud& cloud, double voxel_size, double height);

// Anthropometric limits (fraction of height) of the bone ending at joint j; for shoulders and hips,
// half their spacing; {0, 0} for the pelvis.
std::pair<double, double> boneLengthRange(Joint j);

}  // namespace voxcap

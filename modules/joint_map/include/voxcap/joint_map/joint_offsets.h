#pragma once
// From the body model's joints to a motion-capture skeleton's joint centres. The model's joints are
// the ends of its parts: its wrist is where the forearm's cylinder ends, past the hand's root, and
// its neck where the torso's cylinder does. A skeleton fitted to markers (CMU's, the dataset
// spec's) puts them elsewhere, by amounts that follow the body. So each joint gets one offset,
// fixed in a frame that the pose carries and in units of the torso's length; the offsets are
// learned from tracked poses against the truth (fitJointOffsets, `voxcap offsets`).

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "voxcap/core/skeleton.h"
#include "voxcap/io/joints_csv.h"

namespace voxcap {

// Per joint, (along, left, forward) in joint j's frame (jointFrame), in torso lengths.
struct JointOffsets {
  std::array<Eigen::Vector3d, kNumJoints> offset;
  JointOffsets() { offset.fill(Eigen::Vector3d::Zero()); }
};

// The torso's length (neck to pelvis), the offsets' unit; 0 when the pose has no torso.
double torsoLength(const Skeleton& pose);

// Joint j's frame in `pose`, its axes as rows. For an elbow, wrist, knee or ankle: along the bone
// from its parent, then the body's left made perpendicular to it, then their cross product. For
// the others: the torso's axis (pelvis to neck), the body's left, their cross product. False when
// the pose gives no such frame (a joint missing, a bone of no length, a bone along the left).
bool jointFrame(const Skeleton& pose, Joint j, Eigen::Matrix3d& axes);

// `pose` with every joint moved by its offset; the frames and the torso's length are taken from
// `pose` as given. A joint without a frame stays where it is.
Skeleton applyJointOffsets(const Skeleton& pose, const JointOffsets& offsets);

// A tracked pose and the true one of the same frame.
struct PosePair {
  Skeleton estimate, truth;
};

// The offsets that carry the estimates onto the truths: per joint and axis, the median of the
// offsets observed over the pairs, so the frames where the tracker was lost do not pull it.
// Joints missing from either pose of a pair are left out of that pair. Throws voxcap::Error when
// a joint is observed in no pair.
JointOffsets fitJointOffsets(const std::vector<PosePair>& pairs);

// The pairs of the frames both files give, appended to `pairs`.
void pairByFrame(const std::vector<PoseRow>& estimate, const std::vector<PoseRow>& truth,
                 std::vector<PosePair>& pairs);

// The offsets as the `pose.joint_offsets` step of a pipeline file (YAML, one option per joint).
std::string jointOffsetsStep(const JointOffsets& offsets);

}  // namespace voxcap

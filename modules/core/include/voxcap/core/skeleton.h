#pragma once
// The 15-joint skeleton of the dataset spec (../shared/spec/dataset-format.md) and of the paper
// (Sec. 3: head, neck, root, shoulders, elbows, wrists, hips, knees, ankles). World frame, metres.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>

namespace voxcap {

enum class Joint : int {
  Head = 0,
  Neck,
  Pelvis,
  LShoulder,
  RShoulder,
  LElbow,
  RElbow,
  LWrist,
  RWrist,
  LHip,
  RHip,
  LKnee,
  RKnee,
  LAnkle,
  RAnkle,
};
constexpr int kNumJoints = 15;

inline constexpr int idx(Joint j) { return static_cast<int>(j); }

// Column-name stem of a joint in joints.csv ("l_elbow").
const char* jointName(Joint j);
std::optional<Joint> jointFromName(const std::string& name);
// Parent in the kinematic tree rooted at the pelvis; the pelvis is its own parent.
Joint jointParent(Joint j);
// The mirror joint (l_knee <-> r_knee); centre joints map to themselves.
Joint jointMirror(Joint j);
bool isLeft(Joint j);

// Joint positions of one frame. A joint may be unknown (an empty cell in joints.csv).
struct Skeleton {
  std::array<Eigen::Vector3d, kNumJoints> position;
  std::array<bool, kNumJoints> valid;

  Skeleton();
  const Eigen::Vector3d& operator[](Joint j) const { return position[idx(j)]; }
  void set(Joint j, const Eigen::Vector3d& p) {
    position[idx(j)] = p;
    valid[idx(j)] = true;
  }
  bool has(Joint j) const { return valid[idx(j)]; }
  bool complete() const;
  bool empty() const;
  // Length of the bone from j's parent to j (0 for the pelvis); needs both joints valid.
  double boneLength(Joint j) const;
};

// The body's left, from its shoulders and hips (left minus right of each, summed), made
// perpendicular to the torso's axis (pelvis to neck); unit length, not finite when the pose has
// none.
Eigen::Vector3d torsoLeft(const Skeleton& pose);
// The way the body faces: its left crossed with the torso's axis (pelvis to neck), unit length.
Eigen::Vector3d torsoForward(const Skeleton& pose);
// The same joint positions with left and right swapped (each left joint where its right one was):
// the same body facing the other way.
Skeleton mirrored(const Skeleton& pose);

// Bone lengths indexed by the bone's distal joint (Skeleton::boneLength; the pelvis's is unused).
using BoneLengths = std::array<double, kNumJoints>;
BoneLengths boneLengths(const Skeleton& pose);
// `pose` with the bone lengths of `lengths`: every bone keeps its direction and the pelvis stays,
// so the joints below a changed bone move with it.
Skeleton withBoneLengths(const Skeleton& pose, const BoneLengths& lengths);
Skeleton withBoneLengths(const Skeleton& pose, const Skeleton& lengths);

}  // namespace voxcap

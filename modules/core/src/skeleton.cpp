#include "voxcap/core/skeleton.h"

namespace voxcap {
namespace {

const char* const kNames[kNumJoints] = {"head",    "neck",    "pelvis",  "l_shoulder", "r_shoulder",
                                        "l_elbow", "r_elbow", "l_wrist", "r_wrist",    "l_hip",
                                        "r_hip",   "l_knee",  "r_knee",  "l_ankle",    "r_ankle"};

const Joint kParents[kNumJoints] = {
    Joint::Neck,      Joint::Pelvis,    Joint::Pelvis, Joint::Neck,   Joint::Neck,
    Joint::LShoulder, Joint::RShoulder, Joint::LElbow, Joint::RElbow, Joint::Pelvis,
    Joint::Pelvis,    Joint::LHip,      Joint::RHip,   Joint::LKnee,  Joint::RKnee};

}  // namespace

const char* jointName(Joint j) { return kNames[idx(j)]; }

std::optional<Joint> jointFromName(const std::string& name) {
  for (int i = 0; i < kNumJoints; ++i)
    if (name == kNames[i]) return static_cast<Joint>(i);
  return std::nullopt;
}

Joint jointParent(Joint j) { return kParents[idx(j)]; }

bool isLeft(Joint j) { return kNames[idx(j)][0] == 'l' && kNames[idx(j)][1] == '_'; }

Joint jointMirror(Joint j) {
  const std::string name = kNames[idx(j)];
  if (name.size() > 2 && name[1] == '_') {
    std::string other = name;
    other[0] = name[0] == 'l' ? 'r' : 'l';
    return *jointFromName(other);
  }
  return j;
}

Skeleton::Skeleton() {
  position.fill(Eigen::Vector3d::Zero());
  valid.fill(false);
}

bool Skeleton::complete() const {
  for (bool v : valid)
    if (!v) return false;
  return true;
}

bool Skeleton::empty() const {
  for (bool v : valid)
    if (v) return false;
  return true;
}

Eigen::Vector3d torsoLeft(const Skeleton& pose) {
  Eigen::Vector3d left =
      (pose[Joint::LShoulder] - pose[Joint::RShoulder]) + (pose[Joint::LHip] - pose[Joint::RHip]);
  const Eigen::Vector3d axis = (pose[Joint::Neck] - pose[Joint::Pelvis]).normalized();
  left -= left.dot(axis) * axis;
  return left.normalized();
}

Eigen::Vector3d torsoForward(const Skeleton& pose) {
  return torsoLeft(pose).cross((pose[Joint::Neck] - pose[Joint::Pelvis]).normalized());
}

Skeleton mirrored(const Skeleton& pose) {
  Skeleton out = pose;
  for (int j = 0; j < kNumJoints; ++j) {
    const int m = idx(jointMirror(static_cast<Joint>(j)));
    out.position[j] = pose.position[m];
    out.valid[j] = pose.valid[m];
  }
  return out;
}

double Skeleton::boneLength(Joint j) const {
  const Joint p = jointParent(j);
  if (p == j || !has(j) || !has(p)) return 0.0;
  return (position[idx(j)] - position[idx(p)]).norm();
}

BoneLengths boneLengths(const Skeleton& pose) {
  BoneLengths out{};
  for (int j = 0; j < kNumJoints; ++j) out[j] = pose.boneLength(static_cast<Joint>(j));
  return out;
}

Skeleton withBoneLengths(const Skeleton& pose, const BoneLengths& lengths) {
  // Parents before children.
  const Joint order[] = {Joint::Neck,   Joint::Head,   Joint::LShoulder, Joint::RShoulder,
                         Joint::LElbow, Joint::RElbow, Joint::LWrist,    Joint::RWrist,
                         Joint::LHip,   Joint::RHip,   Joint::LKnee,     Joint::RKnee,
                         Joint::LAnkle, Joint::RAnkle};
  Skeleton out = pose;
  for (Joint j : order) {
    const Joint parent = jointParent(j);
    const Eigen::Vector3d d = pose[j] - pose[parent];
    if (d.norm() > 1e-9) out.set(j, out[parent] + d.normalized() * lengths[idx(j)]);
  }
  return out;
}

Skeleton withBoneLengths(const Skeleton& pose, const Skeleton& lengths) {
  return withBoneLengths(pose, boneLengths(lengths));
}

}  // namespace voxcap

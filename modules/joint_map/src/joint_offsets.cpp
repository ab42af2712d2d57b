#include "voxcap/joint_map/joint_offsets.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "voxcap/core/error.h"

namespace voxcap {
namespace {

// A direction shorter than this (metres, or a unit vector's remainder) gives no axis.
constexpr double kMinAxis = 1e-9;

bool isLimbJoint(Joint j) {
  switch (j) {
    case Joint::LElbow:
    case Joint::RElbow:
    case Joint::LWrist:
    case Joint::RWrist:
    case Joint::LKnee:
    case Joint::RKnee:
    case Joint::LAnkle:
    case Joint::RAnkle:
      return true;
    default:
      return false;
  }
}

double median(std::vector<double>& values) {
  const auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(values.begin(), mid));
}

}  // namespace

double torsoLength(const Skeleton& pose) {
  if (!pose.has(Joint::Neck) || !pose.has(Joint::Pelvis)) return 0.0;
  return (pose[Joint::Neck] - pose[Joint::Pelvis]).norm();
}

bool jointFrame(const Skeleton& pose, Joint j, Eigen::Matrix3d& axes) {
  for (Joint k :
       {Joint::Neck, Joint::Pelvis, Joint::LShoulder, Joint::RShoulder, Joint::LHip, Joint::RHip})
    if (!pose.has(k)) return false;
  const Eigen::Vector3d left =
      (pose[Joint::LShoulder] - pose[Joint::RShoulder]) + (pose[Joint::LHip] - pose[Joint::RHip]);
  Eigen::Vector3d along = pose[Joint::Neck] - pose[Joint::Pelvis];
  if (isLimbJoint(j)) {
    const Joint parent = jointParent(j);
    if (!pose.has(j) || !pose.has(parent)) return false;
    along = pose[j] - pose[parent];
  }
  if (along.norm() < kMinAxis) return false;
  along.normalize();
  const Eigen::Vector3d side = left - left.dot(along) * along;
  if (side.norm() < kMinAxis) return false;
  axes.row(0) = along;
  axes.row(1) = side.normalized();
  axes.row(2) = along.cross(axes.row(1).transpose());
  return true;
}

Skeleton applyJointOffsets(const Skeleton& pose, const JointOffsets& offsets) {
  Skeleton out = pose;
  const double scale = torsoLength(pose);
  if (scale < kMinAxis) return out;
  for (int k = 0; k < kNumJoints; ++k) {
    const Joint j = static_cast<Joint>(k);
    Eigen::Matrix3d axes;
    if (!pose.has(j) || !jointFrame(pose, j, axes)) continue;
    out.set(j, pose[j] + scale * axes.transpose() * offsets.offset[k]);
  }
  return out;
}

JointOffsets fitJointOffsets(const std::vector<PosePair>& pairs) {
  std::array<std::array<std::vector<double>, 3>, kNumJoints> seen;
  for (const PosePair& p : pairs) {
    const double scale = torsoLength(p.estimate);
    if (scale < kMinAxis) continue;
    for (int k = 0; k < kNumJoints; ++k) {
      const Joint j = static_cast<Joint>(k);
      Eigen::Matrix3d axes;
      if (!p.estimate.has(j) || !p.truth.has(j) || !jointFrame(p.estimate, j, axes)) continue;
      const Eigen::Vector3d o = axes * (p.truth[j] - p.estimate[j]) / scale;
      if (!o.allFinite()) continue;
      for (int a = 0; a < 3; ++a) seen[k][a].push_back(o[a]);
    }
  }
  JointOffsets out;
  for (int k = 0; k < kNumJoints; ++k) {
    if (seen[k][0].empty())
      throw Error(std::string("joint offsets: no pose pair gives joint ") +
                  jointName(static_cast<Joint>(k)));
    for (int a = 0; a < 3; ++a) out.offset[k][a] = median(seen[k][a]);
  }
  return out;
}

void pairByFrame(const std::vector<PoseRow>& estimate, const std::vector<PoseRow>& truth,
                 std::vector<PosePair>& pairs) {
  std::map<int, const Skeleton*> by_frame;
  for (const PoseRow& r : truth) by_frame[r.frame] = &r.pose;
  for (const PoseRow& r : estimate)
    if (const auto it = by_frame.find(r.frame); it != by_frame.end() && !r.pose.empty())
      pairs.push_back({r.pose, *it->second});
}

std::string jointOffsetsStep(const JointOffsets& offsets) {
  std::string out = "- type: pose.joint_offsets\n";
  for (int k = 0; k < kNumJoints; ++k) {
    const Eigen::Vector3d& o = offsets.offset[k];
    char line[96];
    std::snprintf(line, sizeof line, "  %s: \"%.4f %.4f %.4f\"\n", jointName(static_cast<Joint>(k)),
                  o.x(), o.y(), o.z());
    out += line;
  }
  return out;
}

}  // namespace voxcap

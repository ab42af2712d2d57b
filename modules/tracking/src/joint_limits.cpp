#include "voxcap/tracking/joint_limits.h"

#include <Eigen/Geometry>

namespace voxcap {
namespace {

// Hips closer than this (metres) give no left-right line; the torso's is used.
constexpr double kMinHipSpan = 0.05;
// A shin may point ahead of its thigh's line by this fraction of its length (hyper-extension).
constexpr double kMaxKneeOverextension = 0.05;
// An upper arm within 60 degrees of straight down hangs (cosine), and its forearm may then point
// back by this fraction of its length at most.
constexpr double kHangingArmCos = 0.5, kMaxElbowBack = 0.1;

}  // namespace

void applyJointLimits(Skeleton& pose, const Eigen::Vector3d& left) {
  const Eigen::Vector3d up = (pose[Joint::Neck] - pose[Joint::Pelvis]).normalized();
  const Eigen::Vector3d forward = left.cross(up).normalized();
  // Knees: the direction "ahead of the thigh's line" is thigh x hip_left, whatever way the thigh
  // points (down and back in a stride, forwards and up in a lunge).
  Eigen::Vector3d hip_left = pose[Joint::LHip] - pose[Joint::RHip];
  hip_left = hip_left.norm() > kMinHipSpan ? Eigen::Vector3d(hip_left.normalized()) : left;
  for (const auto& [hip, knee, ankle] :
       {std::make_tuple(Joint::LHip, Joint::LKnee, Joint::LAnkle),
        std::make_tuple(Joint::RHip, Joint::RKnee, Joint::RAnkle)}) {
    const Eigen::Vector3d thigh = (pose[knee] - pose[hip]).normalized();
    const Eigen::Vector3d ahead_dir = thigh.cross(hip_left);
    if (ahead_dir.norm() < 1e-6) continue;  // a thigh along the hips: no bending plane
    const Eigen::Vector3d ahead = ahead_dir.normalized();
    Eigen::Vector3d shank = pose[ankle] - pose[knee];
    const double len = shank.norm();
    const double over = shank.dot(ahead);
    if (over > kMaxKneeOverextension * len) {
      // Hyper-extended: drop the component ahead (straighten), keep the sideways one.
      shank -= over * ahead;
      pose.set(ankle, pose[knee] + shank.normalized() * len);
    }
  }
  // Elbows do not bend backwards while the upper arm hangs down.
  for (const auto& [sh, el, wr] :
       {std::make_tuple(Joint::LShoulder, Joint::LElbow, Joint::LWrist),
        std::make_tuple(Joint::RShoulder, Joint::RElbow, Joint::RWrist)}) {
    const Eigen::Vector3d upper = (pose[el] - pose[sh]).normalized();
    if (upper.dot(-up) < kHangingArmCos) continue;
    Eigen::Vector3d fore = pose[wr] - pose[el];
    const double len = fore.norm();
    const Eigen::Vector3d ahead = (forward - forward.dot(upper) * upper).normalized();
    const double back = fore.dot(ahead);
    if (back < -kMaxElbowBack * len) {
      fore -= (back + kMaxElbowBack * len) * ahead;
      pose.set(wr, pose[el] + fore.normalized() * len);
    }
  }
}

}  // namespace voxcap

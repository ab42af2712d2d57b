#include "voxcap/init/body_fit.h"

#include "voxcap/fitting/articulated_fit.h"
#include "voxcap/fitting/distance_field.h"

namespace voxcap {
namespace {

bool descendsFrom(Joint j, Joint ancestor) {
  for (Joint k = j; k != Joint::Pelvis; k = jointParent(k))
    if (k == ancestor) return true;
  return false;
}

// Shoulders and hips made symmetric about the neck and the pelvis along one left direction (the
// chest's axis when given, else their own lines) perpendicular to the torso axis (keeping their widths
// and how far below the neck the shoulders sit), each arm and leg moved with its joint: the fit
// carries them rigidly with the torso, so a tilt or turn the junction voxels left in them would stay
// for good.
void squareTorso(Skeleton& pose, const std::optional<Eigen::Vector3d>& across) {
  const Eigen::Vector3d up = (pose[Joint::Neck] - pose[Joint::Pelvis]).normalized();
  Eigen::Vector3d left = (pose[Joint::LShoulder] - pose[Joint::RShoulder]) + (pose[Joint::LHip] - pose[Joint::RHip]);
  if (across && across->allFinite()) left = (across->dot(left) < 0 ? Eigen::Vector3d(-*across) : *across) * left.norm();
  left = (left - left.dot(up) * up).normalized();
  if (!left.allFinite()) return;
  for (const auto& [l, r, centre] : {std::make_tuple(Joint::LShoulder, Joint::RShoulder, Joint::Neck),
                                     std::make_tuple(Joint::LHip, Joint::RHip, Joint::Pelvis)}) {
    const double half = 0.5 * (pose[l] - pose[r]).norm();
    const double along = (0.5 * (pose[l] + pose[r]) - pose[centre]).dot(up);
    for (const auto& [joint, side] : {std::make_pair(l, 1.0), std::make_pair(r, -1.0)}) {
      const Eigen::Vector3d shift = pose[centre] + along * up + side * half * left - pose[joint];
      for (int k = 0; k < kNumJoints; ++k)
        if (descendsFrom(static_cast<Joint>(k), joint)) pose.position[k] += shift;
    }
  }
}

}  // namespace

Skeleton withBoneLengths(const Skeleton& pose, const Skeleton& lengths) {
  Skeleton out = pose;
  const Joint order[] = {Joint::Neck,   Joint::Head,   Joint::LShoulder, Joint::RShoulder, Joint::LElbow,
                         Joint::RElbow, Joint::LWrist, Joint::RWrist,    Joint::LHip,      Joint::RHip,
                         Joint::LKnee,  Joint::RKnee,  Joint::LAnkle,    Joint::RAnkle};
  for (Joint j : order) {
    const Joint parent = jointParent(j);
    const Eigen::Vector3d d = pose[j] - pose[parent];
    if (d.norm() > 1e-9) out.set(j, out[parent] + d.normalized() * lengths.boneLength(j));
  }
  return out;
}

bool fitBodyToVoxels(const LabelledCloud& cloud, double voxel_size, Skeleton& pose, BodyModel& model,
                     const BodyFitOptions& options, const std::vector<Ray>& rays) {
  const FitVoxels voxels = fitVoxels(cloud);
  if (voxels.boundary.size() < 50 || !pose.complete()) return false;
  const DistanceField field(voxels.all, voxel_size);
  ArticulatedFitOptions o;
  o.iterations = options.iterations;
  o.max_voxels = 3000;
  o.volume = options.volume;
  Skeleton fitted = pose;
  squareTorso(fitted, options.across);
  if (!fitArticulated(voxels.boundary, field, model, fitted, o, rays).applied) return false;
  pose = fitted;
  model.updateLengths(pose);  // the torso squared: the shoulder and hip widths may have changed
  return true;
}

}  // namespace voxcap

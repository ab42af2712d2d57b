#pragma once
// Paper Sec. 4.3, Step 3: a limb segment fitted to its voxels with pcl::IterativeClosestPoint,
// customised by composition rather than copied:
//  - WarpPointPivot: a pcl::registration::WarpPointRigid whose 3 parameters are a rotation vector
//    about a fixed pivot (the segment's proximal joint), so the segment stays attached; solved by
//    pcl::registration::TransformationEstimationLM;
//  - LabelDistanceRejector: a pcl::registration::CorrespondenceRejector that drops pairs whose labels
//    differ or that lie farther apart than a bound.
// The distal joint then follows the paper: x_child^t = R x_child^{t-1} + T.

#include <pcl/registration/correspondence_rejection.h>
#include <pcl/registration/warp_point_rigid.h>

#include <Eigen/Core>

#include "voxcap/core/voxel_point.h"

namespace voxcap {

class WarpPointPivot : public pcl::registration::WarpPointRigid<VoxelPoint, VoxelPoint, float> {
 public:
  using Base = pcl::registration::WarpPointRigid<VoxelPoint, VoxelPoint, float>;
  explicit WarpPointPivot(const Eigen::Vector3f& pivot) : Base(3), pivot_(pivot) { setParam(VectorX::Zero(3)); }
  // p: rotation vector (axis * angle, radians) about the pivot.
  void setParam(const VectorX& p) override;

 private:
  Eigen::Vector3f pivot_;
};

class LabelDistanceRejector : public pcl::registration::CorrespondenceRejector {
 public:
  LabelDistanceRejector() { rejection_name_ = "LabelDistanceRejector"; }
  void setClouds(LabelledCloud::ConstPtr source, LabelledCloud::ConstPtr target) {
    source_ = std::move(source);
    target_ = std::move(target);
  }
  void setMaxDistance(float metres) { max_distance_ = metres; }
  void getRemainingCorrespondences(const pcl::Correspondences& original, pcl::Correspondences& remaining) override;

 protected:
  void applyRejection(pcl::Correspondences& correspondences) override;

 private:
  LabelledCloud::ConstPtr source_, target_;
  float max_distance_ = 0.08f;
};

struct LimbFitOptions {
  int iterations = 12;
  float max_distance = 0.08f;  // metres, for the rejector
};

struct LimbFit {
  bool ok = false;
  Eigen::Matrix4f transform = Eigen::Matrix4f::Identity();  // rotation about the pivot (R, T)
  double fitness = 0.0;                                     // mean squared distance of kept pairs
};

// Fits `source` (model points of one part, label = part id) to `target` (voxels with labels), rotating
// about `pivot` only.
LimbFit fitLimbSegment(const LabelledCloud::ConstPtr& source, const LabelledCloud::ConstPtr& target,
                       const Eigen::Vector3f& pivot, const LimbFitOptions& options = {});

}  // namespace voxcap

#pragma once
// Paper Sec. 4.3, Step 3: a limb segment fitted to its voxels with pcl::IterativeClosestPoint,
// customised by composition rather than copied:
//  - PivotRotationEstimation (the default): a pcl::registration::TransformationEstimation that
//    finds the rotation about a fixed pivot (the segment's proximal joint) in closed form, so the
//    segment stays attached: with both point sets taken relative to the pivot, the least-squares
//    rotation is Kabsch's, from the SVD of their 3x3 cross-covariance. Same objective as the LM
//    route below, its exact minimum, in a fraction of the time (docs/method.md).
//  - WarpPointPivot: a pcl::registration::WarpPointRigid whose 3 parameters are a rotation vector
//    about the pivot, solved by pcl::registration::TransformationEstimationLM (LimbEstimator::LM);
//  - LatticeCorrespondenceEstimation: a pcl::registration::CorrespondenceEstimationBase that pairs
//    each model point with its nearest voxel of the chain's labels by walking the voxel grid
//    (voxel_lattice.h): the same pairs as PCL's k-d tree search over those voxels, without a tree
//    to build per chain, in a fraction of the search time;
//  - LabelDistanceRejector: a pcl::registration::CorrespondenceRejector that drops pairs whose
//  labels
//    differ or that lie farther apart than a bound.
// The distal joint then follows the paper: x_child^t = R x_child^{t-1} + T.

#include <pcl/registration/correspondence_estimation.h>
#include <pcl/registration/correspondence_rejection.h>
#include <pcl/registration/transformation_estimation.h>
#include <pcl/registration/warp_point_rigid.h>

#include <Eigen/Core>
#include <string>

#include "voxcap/core/voxel_point.h"
#include "voxcap/tracking/voxel_lattice.h"

namespace voxcap {

class WarpPointPivot : public pcl::registration::WarpPointRigid<VoxelPoint, VoxelPoint, float> {
 public:
  using Base = pcl::registration::WarpPointRigid<VoxelPoint, VoxelPoint, float>;
  explicit WarpPointPivot(const Eigen::Vector3f& pivot) : Base(3), pivot_(pivot) {
    setParam(VectorX::Zero(3));
  }
  // p: rotation vector (axis * angle, radians) about the pivot.
  void setParam(const VectorX& p) override;

 private:
  Eigen::Vector3f pivot_;
};

class PivotRotationEstimation
    : public pcl::registration::TransformationEstimation<VoxelPoint, VoxelPoint, float> {
 public:
  using Cloud = pcl::PointCloud<VoxelPoint>;
  explicit PivotRotationEstimation(const Eigen::Vector3f& pivot) : pivot_(pivot) {}
  void estimateRigidTransformation(const Cloud& src, const Cloud& tgt, Matrix4& T) const override;
  void estimateRigidTransformation(const Cloud& src, const pcl::Indices& src_idx, const Cloud& tgt,
                                   Matrix4& T) const override;
  void estimateRigidTransformation(const Cloud& src, const pcl::Indices& src_idx, const Cloud& tgt,
                                   const pcl::Indices& tgt_idx, Matrix4& T) const override;
  void estimateRigidTransformation(const Cloud& src, const Cloud& tgt,
                                   const pcl::Correspondences& pairs, Matrix4& T) const override;

 private:
  Eigen::Vector3f pivot_;
};

class LatticeCorrespondenceEstimation
    : public pcl::registration::CorrespondenceEstimationBase<VoxelPoint, VoxelPoint, float> {
 public:
  using Base = pcl::registration::CorrespondenceEstimationBase<VoxelPoint, VoxelPoint, float>;
  // Pairs with the voxels of `lattice` whose label has its bit set in `labels`; the lattice must
  // outlive the estimation.
  LatticeCorrespondenceEstimation(const VoxelLattice& lattice, unsigned labels)
      : lattice_(&lattice), labels_(labels) {
    corr_name_ = "LatticeCorrespondenceEstimation";
  }
  // For every source point (input_), its nearest such voxel within max_distance metres;
  // Correspondence::distance is squared, as PCL's.
  void determineCorrespondences(pcl::Correspondences& correspondences,
                                double max_distance) override;
  // Not offered (the limb ICP does not ask for it): throws std::logic_error.
  void determineReciprocalCorrespondences(pcl::Correspondences& correspondences,
                                          double max_distance) override;
  Base::Ptr clone() const override {
    return std::make_shared<LatticeCorrespondenceEstimation>(*this);
  }

 private:
  const VoxelLattice* lattice_;
  unsigned labels_;
};

class LabelDistanceRejector : public pcl::registration::CorrespondenceRejector {
 public:
  LabelDistanceRejector() { rejection_name_ = "LabelDistanceRejector"; }
  void setClouds(LabelledCloud::ConstPtr source, LabelledCloud::ConstPtr target) {
    source_ = std::move(source);
    target_ = std::move(target);
  }
  void setMaxDistance(float metres) { max_distance_ = metres; }
  void getRemainingCorrespondences(const pcl::Correspondences& original,
                                   pcl::Correspondences& remaining) override;

 protected:
  void applyRejection(pcl::Correspondences& correspondences) override;

 private:
  LabelledCloud::ConstPtr source_, target_;
  float max_distance_ = 0.08f;
};

enum class LimbEstimator { PivotSvd, LM };
// "svd" or "lm" (the track stage's limb_estimator); throws voxcap::Error naming both otherwise.
LimbEstimator parseLimbEstimator(const std::string& name);

struct LimbFitOptions {
  int iterations = 4;
  float max_distance = 0.08f;  // metres, for the rejector
  LimbEstimator estimator = LimbEstimator::PivotSvd;
};

// The target of one limb chain's fits: the frame's labelled voxels, and the labels the chain may
// pair with (bit l: label l; its own parts' and the torso's, whose pairs the rejector then drops).
struct LimbTarget {
  const VoxelLattice& voxels;
  unsigned labels;
};

struct LimbFit {
  bool ok = false;
  Eigen::Matrix4f transform = Eigen::Matrix4f::Identity();  // rotation about the pivot (R, T)
};

// Fits `source` (model points of one part, label = part id) to `target` (voxels with labels),
// rotating about `pivot` only.
LimbFit fitLimbSegment(const LabelledCloud::ConstPtr& source, const LimbTarget& target,
                       const Eigen::Vector3f& pivot, const LimbFitOptions& options = {});

}  // namespace voxcap

// The one translation unit that instantiates PCL's registration templates for VoxelPoint.
#include "voxcap/tracking/limb_icp.h"

#include <pcl/console/print.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_lm.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <stdexcept>

#include "voxcap/core/error.h"

namespace voxcap {

LimbEstimator parseLimbEstimator(const std::string& name) {
  if (name == "svd") return LimbEstimator::PivotSvd;
  if (name == "lm") return LimbEstimator::LM;
  throw Error("must be svd or lm, not '" + name + "'");
}

void WarpPointPivot::setParam(const VectorX& p) {
  const Eigen::Vector3f w(p[0], p[1], p[2]);
  const float angle = w.norm();
  const Eigen::Matrix3f R = angle > 1e-9f ? Eigen::AngleAxisf(angle, w / angle).toRotationMatrix()
                                          : Eigen::Matrix3f::Identity();
  transform_matrix_.setIdentity();
  transform_matrix_.topLeftCorner<3, 3>() = R;
  transform_matrix_.block<3, 1>(0, 3) = pivot_ - R * pivot_;
}

namespace {

// Kabsch about a fixed pivot: R minimising sum |R (p - c) - (q - c)|^2, as x -> R x + (c - R c).
template <typename PairAt>
Eigen::Matrix4f pivotRotation(const Eigen::Vector3f& c, std::size_t n, PairAt pair) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const std::pair<Eigen::Vector3f, Eigen::Vector3f> pq = pair(i);
    const Eigen::Vector3d p = (pq.first - c).cast<double>(), q = (pq.second - c).cast<double>();
    H += p * q.transpose();
  }
  Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
  if (n < 2) return T;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) =
      (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;  // no reflection
  const Eigen::Matrix3f R = (svd.matrixV() * D * svd.matrixU().transpose()).cast<float>();
  T.topLeftCorner<3, 3>() = R;
  T.block<3, 1>(0, 3) = c - R * c;
  return T;
}

}  // namespace

void PivotRotationEstimation::estimateRigidTransformation(const Cloud& src, const Cloud& tgt,
                                                          Matrix4& T) const {
  const std::size_t n = std::min(src.size(), tgt.size());
  T = pivotRotation(pivot_, n, [&](std::size_t i) {
    return std::make_pair(src[i].getVector3fMap().eval(), tgt[i].getVector3fMap().eval());
  });
}

void PivotRotationEstimation::estimateRigidTransformation(const Cloud& src,
                                                          const pcl::Indices& src_idx,
                                                          const Cloud& tgt, Matrix4& T) const {
  const std::size_t n = std::min(src_idx.size(), tgt.size());
  T = pivotRotation(pivot_, n, [&](std::size_t i) {
    return std::make_pair(src[src_idx[i]].getVector3fMap().eval(), tgt[i].getVector3fMap().eval());
  });
}

void PivotRotationEstimation::estimateRigidTransformation(const Cloud& src,
                                                          const pcl::Indices& src_idx,
                                                          const Cloud& tgt,
                                                          const pcl::Indices& tgt_idx,
                                                          Matrix4& T) const {
  const std::size_t n = std::min(src_idx.size(), tgt_idx.size());
  T = pivotRotation(pivot_, n, [&](std::size_t i) {
    return std::make_pair(src[src_idx[i]].getVector3fMap().eval(),
                          tgt[tgt_idx[i]].getVector3fMap().eval());
  });
}

void PivotRotationEstimation::estimateRigidTransformation(const Cloud& src, const Cloud& tgt,
                                                          const pcl::Correspondences& pairs,
                                                          Matrix4& T) const {
  T = pivotRotation(pivot_, pairs.size(), [&](std::size_t i) {
    return std::make_pair(src[pairs[i].index_query].getVector3fMap().eval(),
                          tgt[pairs[i].index_match].getVector3fMap().eval());
  });
}

void LatticeCorrespondenceEstimation::determineCorrespondences(
    pcl::Correspondences& correspondences, double max_distance) {
  correspondences.clear();
  if (!input_) return;
  correspondences.reserve(input_->size());
  const float reach = static_cast<float>(std::min(max_distance, 1e3));
  for (std::size_t i = 0; i < input_->size(); ++i) {
    float squared = 0;
    const int n = lattice_->nearest((*input_)[i].getVector3fMap(), labels_, reach, squared);
    if (n >= 0) correspondences.emplace_back(static_cast<int>(i), n, squared);
  }
}

void LatticeCorrespondenceEstimation::determineReciprocalCorrespondences(pcl::Correspondences&,
                                                                         double) {
  throw std::logic_error(
      "LatticeCorrespondenceEstimation: reciprocal correspondences are not offered");
}

void LabelDistanceRejector::applyRejection(pcl::Correspondences& correspondences) {
  getRemainingCorrespondences(*input_correspondences_, correspondences);
}

void LabelDistanceRejector::getRemainingCorrespondences(const pcl::Correspondences& original,
                                                        pcl::Correspondences& remaining) {
  remaining.clear();
  const float max2 = max_distance_ * max_distance_;
  for (const pcl::Correspondence& c : original) {
    if (c.index_match < 0 || c.distance > max2) continue;  // distances are squared
    if (source_ && target_ && (*source_)[c.index_query].label != (*target_)[c.index_match].label)
      continue;
    remaining.push_back(c);
  }
}

LimbFit fitLimbSegment(const LabelledCloud::ConstPtr& source, const LimbTarget& target,
                       const Eigen::Vector3f& pivot, const LimbFitOptions& opt) {
  LimbFit fit;
  const LabelledCloud::ConstPtr& voxels = target.voxels.cloud();
  if (!source || !voxels || voxels->size() < 3 || source->size() < 3) return fit;
  // Too few pairs after rejection is an ordinary outcome here (fit.ok says so): keep PCL quiet
  // about it.
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
  pcl::IterativeClosestPoint<VoxelPoint, VoxelPoint> icp;
  if (opt.estimator == LimbEstimator::LM) {
    auto lm = std::make_shared<
        pcl::registration::TransformationEstimationLM<VoxelPoint, VoxelPoint, float>>();
    lm->setWarpFunction(std::make_shared<WarpPointPivot>(pivot));
    icp.setTransformationEstimation(lm);
  } else {
    icp.setTransformationEstimation(std::make_shared<PivotRotationEstimation>(pivot));
  }
  auto rejector = std::make_shared<LabelDistanceRejector>();
  rejector->setClouds(source, voxels);
  rejector->setMaxDistance(opt.max_distance);
  icp.addCorrespondenceRejector(rejector);
  icp.setMaxCorrespondenceDistance(opt.max_distance);
  icp.setMaximumIterations(opt.iterations);
  icp.setTransformationEpsilon(1e-7);
  icp.setEuclideanFitnessEpsilon(1e-7);
  icp.setCorrespondenceEstimation(
      std::make_shared<LatticeCorrespondenceEstimation>(target.voxels, target.labels));
  icp.setInputSource(source);
  icp.setInputTarget(voxels);
  icp.setSearchMethodTarget(icp.getSearchMethodTarget(), true);  // no k-d tree: the lattice answers
  LabelledCloud aligned;
  icp.align(aligned);
  fit.transform = icp.getFinalTransformation();
  fit.ok = icp.hasConverged();
  return fit;
}

}  // namespace voxcap

// The one translation unit that instantiates PCL's registration templates for VoxelPoint.
#include "voxcap/tracking/limb_icp.h"

#include <pcl/console/print.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_lm.h>

#include <Eigen/Geometry>

namespace voxcap {

void WarpPointPivot::setParam(const VectorX& p) {
  const Eigen::Vector3f w(p[0], p[1], p[2]);
  const float angle = w.norm();
  const Eigen::Matrix3f R =
      angle > 1e-9f ? Eigen::AngleAxisf(angle, w / angle).toRotationMatrix() : Eigen::Matrix3f::Identity();
  transform_matrix_.setIdentity();
  transform_matrix_.topLeftCorner<3, 3>() = R;
  transform_matrix_.block<3, 1>(0, 3) = pivot_ - R * pivot_;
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
    if (source_ && target_ && (*source_)[c.index_query].label != (*target_)[c.index_match].label) continue;
    remaining.push_back(c);
  }
}

LimbFit fitLimbSegment(const LabelledCloud::ConstPtr& source, const LabelledCloud::ConstPtr& target,
                       const Eigen::Vector3f& pivot, const LimbFitOptions& opt) {
  LimbFit fit;
  if (!source || !target || source->size() < 3 || target->size() < 3) return fit;
  // Too few pairs after rejection is an ordinary outcome here (fit.ok says so): keep PCL quiet about it.
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
  pcl::IterativeClosestPoint<VoxelPoint, VoxelPoint> icp;
  auto estimation = std::make_shared<pcl::registration::TransformationEstimationLM<VoxelPoint, VoxelPoint, float>>();
  estimation->setWarpFunction(std::make_shared<WarpPointPivot>(pivot));
  icp.setTransformationEstimation(estimation);
  auto rejector = std::make_shared<LabelDistanceRejector>();
  rejector->setClouds(source, target);
  rejector->setMaxDistance(opt.max_distance);
  icp.addCorrespondenceRejector(rejector);
  icp.setMaxCorrespondenceDistance(opt.max_distance);
  icp.setMaximumIterations(opt.iterations);
  icp.setTransformationEpsilon(1e-7);
  icp.setEuclideanFitnessEpsilon(1e-7);
  icp.setInputSource(source);
  icp.setInputTarget(target);
  LabelledCloud aligned;
  icp.align(aligned);
  fit.transform = icp.getFinalTransformation();
  fit.ok = icp.hasConverged();
  fit.fitness = icp.getFitnessScore(opt.max_distance);
  return fit;
}

}  // namespace voxcap

#include "voxcap/tracking/global_fit.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/common/transforms.h>
#include <pcl/registration/transformation_estimation_svd.h>

namespace voxcap {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr toCloud(const std::vector<Eigen::Vector3f>& pts) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr c(new pcl::PointCloud<pcl::PointXYZ>);
  c->reserve(pts.size());
  for (const auto& p : pts) c->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return c;
}

// Nearest-voxel pairs within the bound; returns the mean distance.
double pairUp(const pcl::KdTreeFLANN<pcl::PointXYZ>& tree,
              const pcl::PointCloud<pcl::PointXYZ>& model, double max_distance,
              pcl::Correspondences& pairs) {
  pairs.clear();
  pcl::Indices k(1);
  std::vector<float> d2(1);
  double sum = 0;
  for (std::size_t i = 0; i < model.size(); ++i) {
    if (tree.nearestKSearch(model[i], 1, k, d2) != 1 || d2[0] > max_distance * max_distance)
      continue;
    pairs.emplace_back(static_cast<int>(i), k[0], d2[0]);
    sum += std::sqrt(d2[0]);
  }
  return pairs.empty() ? 1e9 : sum / pairs.size();
}

}  // namespace

GlobalFit globalFit(const std::vector<Eigen::Vector3f>& model_points,
                    const std::vector<Eigen::Vector3f>& surface, double max_distance,
                    int iterations) {
  GlobalFit fit;
  if (model_points.size() < 10 || surface.size() < 10) return fit;
  const auto target = toCloud(surface);
  auto source = toCloud(model_points);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(target);
  pcl::registration::TransformationEstimationSVD<pcl::PointXYZ, pcl::PointXYZ> svd;
  pcl::Correspondences pairs;
  fit.residual_before = pairUp(tree, *source, max_distance, pairs);
  Eigen::Matrix4f total = Eigen::Matrix4f::Identity();
  pcl::PointCloud<pcl::PointXYZ> moved;
  for (int it = 0; it < iterations && pairs.size() >= 10; ++it) {
    Eigen::Matrix4f step;
    svd.estimateRigidTransformation(*source, *target, pairs, step);
    total = step * total;
    pcl::transformPointCloud(*toCloud(model_points), moved, total);
    *source = moved;
    pairUp(tree, *source, max_distance, pairs);
  }
  // Residual over the same bound, for the accept test.
  fit.residual_after = pairUp(tree, *source, max_distance, pairs);
  if (fit.residual_after < fit.residual_before) {
    fit.applied = true;
    fit.transform = total;
  }
  return fit;
}

}  // namespace voxcap

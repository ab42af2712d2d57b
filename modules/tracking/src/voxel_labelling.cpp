#include "voxcap/tracking/voxel_labelling.h"

#include <Eigen/Dense>
#include <limits>

#include "voxcap/core/error.h"

namespace voxcap {
namespace {

// Eq. (5)'s statistics come from model surface samples this many metres apart (and the axis).
constexpr double kSampleSpacing = 0.03;
// The cylinder labelling leaves a voxel unlabelled when no part lies within this reach:
// kCylinderReachVoxels voxels plus kCylinderReach metres.
constexpr double kCylinderReachVoxels = 2.5, kCylinderReach = 0.03;

}  // namespace

LabelMethod parseLabelMethod(const std::string& name) {
  if (name == "mahalanobis") return LabelMethod::Mahalanobis;
  if (name == "cylinder") return LabelMethod::Cylinder;
  throw Error("unknown labelling '" + name + "' (valid: mahalanobis, cylinder)");
}

std::vector<PartGaussian> partGaussians(const std::vector<ModelPoint>& pts, double reg) {
  std::vector<Eigen::Vector3d> sum(kNumParts, Eigen::Vector3d::Zero());
  std::vector<Eigen::Matrix3d> outer(kNumParts, Eigen::Matrix3d::Zero());
  std::vector<int> n(kNumParts, 0);
  for (const ModelPoint& p : pts) {
    const int i = idx(p.part) - 1;
    sum[i] += p.position;
    outer[i] += p.position * p.position.transpose();
    ++n[i];
  }
  std::vector<PartGaussian> g(kNumParts);
  for (int i = 0; i < kNumParts; ++i) {
    if (n[i] == 0) {
      g[i] = {Eigen::Vector3d::Constant(1e6), Eigen::Matrix3d::Identity()};
      continue;
    }
    const Eigen::Vector3d mean = sum[i] / n[i];
    const Eigen::Matrix3d cov =
        outer[i] / n[i] - mean * mean.transpose() + reg * reg * Eigen::Matrix3d::Identity();
    g[i] = {mean, cov.inverse()};
  }
  return g;
}

std::vector<std::uint8_t> labelVoxels(const std::vector<Eigen::Vector3f>& voxels,
                                      const BodyModel& model, const Skeleton& pose,
                                      LabelMethod method, double voxel_size, double max_distance) {
  std::vector<std::uint8_t> labels(voxels.size(), 0);
  if (method == LabelMethod::Mahalanobis) {
    // Volume samples: the axis and two rings, so the statistics describe a solid cylinder.
    std::vector<ModelPoint> pts = model.sampleSurface(pose, kSampleSpacing);
    for (const Cylinder& c : model.cylinders()) {
      Eigen::Vector3d a, b;
      model.axis(c.part, pose, a, b);
      for (int i = 0; i <= 10; ++i) pts.push_back({a + (b - a) * (i / 10.0), c.part});
    }
    const std::vector<PartGaussian> g = partGaussians(pts, voxel_size);
    for (std::size_t v = 0; v < voxels.size(); ++v) {
      const Eigen::Vector3d x = voxels[v].cast<double>();
      double best = max_distance;
      for (int i = 0; i < kNumParts; ++i) {
        const Eigen::Vector3d d = x - g[i].mean;
        const double m = d.dot(g[i].inverse_covariance * d);  // Eq. (5)
        if (m < best) best = m, labels[v] = static_cast<std::uint8_t>(i + 1);
      }
    }
    return labels;
  }
  for (std::size_t v = 0; v < voxels.size(); ++v) {
    const Eigen::Vector3d x = voxels[v].cast<double>();
    double best = kCylinderReachVoxels * voxel_size + kCylinderReach;
    for (int i = 0; i < kNumParts; ++i) {
      const double d = model.distanceToPart(partAt(i), pose, x);
      if (d < best) best = d, labels[v] = static_cast<std::uint8_t>(i + 1);
    }
  }
  return labels;
}

}  // namespace voxcap

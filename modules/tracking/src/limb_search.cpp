#include "voxcap/tracking/limb_search.h"

#include <Eigen/Geometry>
#include <cmath>

#include "voxcap/tracking/segment_count.h"

namespace voxcap {

std::vector<Eigen::Vector3d> capDirections(const Eigen::Vector3d& axis, double max_angle, int n) {
  const Eigen::Vector3d a = axis.normalized(), u = a.unitOrthogonal(), w = a.cross(u);
  std::vector<Eigen::Vector3d> out{a};
  const double lo = std::cos(max_angle);
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (1.0 - lo) * (i + 0.5) / n;
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    const double phi = i * M_PI * (3.0 - std::sqrt(5.0));
    out.push_back(z * a + r * (std::cos(phi) * u + std::sin(phi) * w));
  }
  return out;
}

SegmentSearch searchSegmentDirection(const std::vector<Eigen::Vector3f>& voxels,
                                     const Eigen::Vector3d& pivot, const Eigen::Vector3d& predicted,
                                     double length, double radius, double max_angle, int samples) {
  const PivotVoxels near(voxels, pivot.cast<float>(), static_cast<float>(length + radius));
  SegmentSearch best;
  best.direction = predicted.normalized();
  double best_score = -1e9;
  for (const Eigen::Vector3d& d : capDirections(predicted, max_angle, samples)) {
    const int count = near.countInside(d.cast<float>(), static_cast<float>(length / 6),
                                       static_cast<float>(length), static_cast<float>(radius));
    const double angle = std::acos(std::clamp(d.dot(predicted.normalized()), -1.0, 1.0));
    const double score = count - 2.0 * angle / max_angle;
    if (score > best_score) best_score = score, best.direction = d, best.count = count;
  }
  return best;
}

}  // namespace voxcap

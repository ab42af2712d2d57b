#include "voxcap/tracking/limb_search.h"

#include <Eigen/Geometry>
#include <cmath>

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

SegmentSearch searchSegmentDirection(const std::vector<Eigen::Vector3f>& voxels, const Eigen::Vector3d& pivot,
                                     const Eigen::Vector3d& predicted, double length, double radius, double max_angle,
                                     int samples, const Eigen::Vector3d& parent, double min_dot) {
  // The voxels within reach, relative to the pivot, as separate coordinate arrays (with their
  // squared lengths) so that the count below runs over all of them in vector instructions.
  std::vector<float> qx, qy, qz, q2;
  const float reach2 = static_cast<float>((length + radius) * (length + radius));
  const Eigen::Vector3f p = pivot.cast<float>();
  for (const auto& v : voxels) {
    const Eigen::Vector3f q = v - p;
    if (q.squaredNorm() > reach2) continue;
    qx.push_back(q.x()), qy.push_back(q.y()), qz.push_back(q.z()), q2.push_back(q.squaredNorm());
  }
  const int n = static_cast<int>(qx.size());
  SegmentSearch best;
  best.direction = predicted.normalized();
  double best_score = -1e9;
  const float r2 = static_cast<float>(radius * radius), lo = static_cast<float>(length / 6), hi = static_cast<float>(length);
  for (const Eigen::Vector3d& d : capDirections(predicted, max_angle, samples)) {
    if (parent.squaredNorm() > 0 && d.dot(parent) < min_dot) continue;
    const float dx = static_cast<float>(d.x()), dy = static_cast<float>(d.y()), dz = static_cast<float>(d.z());
    // A voxel counts when it lies along the segment (lo..hi from the pivot) within the radius of
    // its axis: |q|^2 - t^2 is its squared distance from the axis (d is a unit vector).
    int count = 0;
    for (int i = 0; i < n; ++i) {
      const float t = qx[i] * dx + qy[i] * dy + qz[i] * dz;
      count += (t >= lo) & (t <= hi) & (q2[i] - t * t <= r2);
    }
    const double angle = std::acos(std::clamp(d.dot(predicted.normalized()), -1.0, 1.0));
    const double score = count - 2.0 * angle / max_angle;
    if (score > best_score) best_score = score, best.direction = d, best.count = count;
  }
  return best;
}

}  // namespace voxcap

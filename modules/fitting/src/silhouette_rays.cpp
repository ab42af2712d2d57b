#include "voxcap/fitting/silhouette_rays.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace voxcap {

std::vector<Ray> silhouetteRays(const std::vector<Camera>& cameras,
                                const std::vector<cv::Mat>& masks, int max_rays) {
  std::vector<Ray> rays;
  double total = 0;
  for (std::size_t c = 0; c < masks.size() && c < cameras.size(); ++c)
    if (!masks[c].empty()) total += cv::countNonZero(masks[c]);
  if (!(total > 0) || max_rays <= 0) return rays;
  const int cell = std::max(1, static_cast<int>(std::lround(std::sqrt(total / max_rays))));
  for (std::size_t c = 0; c < masks.size() && c < cameras.size(); ++c) {
    const cv::Mat& m = masks[c];
    if (m.empty()) continue;
    for (int y = cell / 2; y < m.rows; y += cell) {
      const std::uint8_t* row = m.ptr<std::uint8_t>(y);
      for (int x = cell / 2; x < m.cols; x += cell)
        if (row[x]) rays.push_back(cameras[c].ray(Eigen::Vector2d(x, y)));
    }
  }
  return rays;
}

double segmentRayDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Ray& ray,
                          Eigen::Vector3d* closest, Eigen::Vector3d* away) {
  // The squared distance from a + t (b - a) to the line is a convex quadratic in t: its minimiser,
  // clamped to [0, 1], is the segment's closest point.
  const Eigen::Vector3d d = b - a, w = a - ray.origin;
  const double dd = d.squaredNorm(), du = d.dot(ray.direction), denom = dd - du * du;
  const double t =
      denom > 1e-12 ? std::clamp((du * w.dot(ray.direction) - d.dot(w)) / denom, 0.0, 1.0) : 0.0;
  const Eigen::Vector3d p = w + t * d;  // closest segment point, relative to the ray's origin
  const Eigen::Vector3d off = p - p.dot(ray.direction) * ray.direction;
  const double distance = off.norm();
  if (closest) *closest = a + t * d;
  if (away) *away = distance > 1e-12 ? Eigen::Vector3d(off / distance) : Eigen::Vector3d::Zero();
  return distance;
}

}  // namespace voxcap

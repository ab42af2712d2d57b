#include "voxcap/tracking/head_tracker.h"

#include <cmath>

namespace voxcap {
namespace {

// The neck's junction voxels lie in a shell just outside the head's sphere: kNeckRingVoxels voxels
// plus kNeckRing metres thick.
constexpr double kNeckRingVoxels = 1.5, kNeckRing = 0.02;

}  // namespace
namespace {

Eigen::Vector3d centroidWithin(const std::vector<Eigen::Vector3f>& v, const Eigen::Vector3d& c,
                               double r, int* n) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  *n = 0;
  const float r2 = static_cast<float>(r * r);
  const Eigen::Vector3f cf = c.cast<float>();
  for (const auto& p : v)
    if ((p - cf).squaredNorm() <= r2) sum += p.cast<double>(), ++*n;
  return *n ? Eigen::Vector3d(sum / *n) : c;
}

}  // namespace

HeadFit fitHead(const std::vector<Eigen::Vector3f>& all, double voxel_size,
                const Eigen::Vector3d& prev_head, const Eigen::Vector3d& prev_neck, double r,
                double head_to_neck, const HeadOptions& opt) {
  HeadFit fit;
  // Only voxels that the template can reach.
  const double reach = opt.search_radius + r + opt.crust;
  std::vector<Eigen::Vector3f> v;
  const Eigen::Vector3f ph = prev_head.cast<float>();
  for (const auto& p : all)
    if ((p - ph).squaredNorm() <= reach * reach) v.push_back(p);
  if (v.size() < 10) return fit;

  // C_0: the best template position on a grid (two voxels apart) around the previous head.
  const double step = 2 * voxel_size;
  const int n = static_cast<int>(std::ceil(opt.search_radius / step));
  const float r2 = static_cast<float>(r * r),
              o2 = static_cast<float>((r + opt.crust) * (r + opt.crust));
  double best = -1e9;
  Eigen::Vector3d c0 = prev_head;
  for (int k = -n; k <= n; ++k)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        const Eigen::Vector3d c = prev_head + step * Eigen::Vector3d(i, j, k);
        if ((c - prev_head).norm() > opt.search_radius + 1e-9) continue;
        const Eigen::Vector3f cf = c.cast<float>();
        int inside = 0, crust = 0;
        for (const auto& p : v) {
          const float d2 = (p - cf).squaredNorm();
          inside += d2 <= r2;
          crust += d2 > r2 && d2 <= o2;
        }
        const double score = inside - crust;
        if (score > best) best = score, c0 = c;
      }
  fit.crust_centre = c0;

  // Eq. (4): walk from the previous head towards C_0 until the sphere's centroid is its centre.
  const double dist = (c0 - prev_head).norm();
  const Eigen::Vector3d u =
      dist > 1e-9 ? Eigen::Vector3d((c0 - prev_head) / dist) : Eigen::Vector3d::Zero();
  Eigen::Vector3d N = prev_head;
  int count = 0;
  for (double i = 0; i <= dist + voxel_size; i += voxel_size) {
    N = prev_head + std::min(i, dist) * u;
    const Eigen::Vector3d C = centroidWithin(v, N, r, &count);
    ++fit.iterations;
    if ((C - N).norm() < opt.thresh) break;
  }
  for (int s = 0; s < opt.mean_shift_steps; ++s) {
    const Eigen::Vector3d C = centroidWithin(v, N, r, &count);
    if (count < 5) break;
    N = C;
  }
  fit.head = N;

  // Neck: the junction voxels below the head, just outside its sphere.
  const Eigen::Vector3d down = (prev_neck - prev_head).normalized();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int m = 0;
  const double lo = r, hi = r + kNeckRingVoxels * voxel_size + kNeckRing;
  for (const auto& p : v) {
    const Eigen::Vector3d d = p.cast<double>() - N;
    const double len = d.norm();
    if (len >= lo && len <= hi && d.dot(down) > 0.5 * len) sum += p.cast<double>(), ++m;
  }
  const Eigen::Vector3d toward = m > 3 ? Eigen::Vector3d((sum / m - N).normalized()) : down;
  fit.neck = N + head_to_neck * toward;
  fit.ok = true;
  return fit;
}

}  // namespace voxcap

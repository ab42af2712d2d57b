#include "voxcap/fitting/distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace voxcap {

void distanceTransform1d(const std::vector<float>& f, std::vector<float>& d, std::vector<int>& v, std::vector<float>& z) {
  const int n = static_cast<int>(f.size());
  d.resize(n);
  v.resize(n);
  z.resize(n + 1);
  const float inf = std::numeric_limits<float>::infinity();
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  auto meet = [&](int q, int p) { return ((f[q] + q * q) - (f[p] + p * p)) / (2.0f * (q - p)); };
  for (int q = 1; q < n; ++q) {
    float s = meet(q, v[k]);
    while (s <= z[k]) s = meet(q, v[--k]);  // z[0] = -inf ends the loop
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const float dq = static_cast<float>(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

DistanceField::DistanceField(const std::vector<Eigen::Vector3f>& voxels, double voxel_size, double margin)
    : size_(voxel_size), far_(margin) {
  if (voxels.empty() || !(voxel_size > 0)) return;
  Eigen::Vector3d lo = voxels[0].cast<double>(), hi = lo;
  for (const auto& p : voxels) lo = lo.cwiseMin(p.cast<double>()), hi = hi.cwiseMax(p.cast<double>());
  const int pad = static_cast<int>(std::ceil(margin / voxel_size));
  origin_ = lo - Eigen::Vector3d::Constant((pad + 0.5) * voxel_size);
  nx_ = static_cast<int>(std::lround((hi.x() - lo.x()) / voxel_size)) + 2 * pad + 1;
  ny_ = static_cast<int>(std::lround((hi.y() - lo.y()) / voxel_size)) + 2 * pad + 1;
  nz_ = static_cast<int>(std::lround((hi.z() - lo.z()) / voxel_size)) + 2 * pad + 1;
  const float big = 1e10f;
  cells_.assign(static_cast<std::size_t>(nx_) * ny_ * nz_, big);
  auto index = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * ny_ + j) * nx_ + i; };
  // Which vertical lines (i, j) hold a voxel, and which planes of constant i.
  std::vector<char> column(static_cast<std::size_t>(nx_) * ny_, 0), reached(nx_, 0);
  for (const auto& p : voxels) {
    const Eigen::Vector3d c = (p.cast<double>() - origin_) / voxel_size;
    const int i = static_cast<int>(std::floor(c.x())), j = static_cast<int>(std::floor(c.y())),
              k = static_cast<int>(std::floor(c.z()));
    if (i < 0 || j < 0 || k < 0 || i >= nx_ || j >= ny_ || k >= nz_) continue;
    cells_[index(i, j, k)] = 0;
    column[static_cast<std::size_t>(j) * nx_ + i] = reached[i] = 1;
  }
  // The three 1-D passes, vertical lines first: most of them miss a standing subject and stay far
  // (skipped), and so do the planes of constant x that no voxel's column reaches in the second
  // pass. The last pass runs along x, contiguous in memory, and converts to metres as it writes:
  // from the nearest centre to the nearest voxel's boundary, half a voxel less (a cube's inscribed
  // half-width; the carved surface lies between the last occupied and the first empty centre).
  // The squared distances are whole numbers of cells, exact in floats, so the order of the passes
  // does not change the result.
  std::vector<float> f, d, z;
  std::vector<int> v;
  // One pass along lines whose cells lie `stride` apart, the line of offset i in [0, nx) starting at
  // base + i; only lines with take(i).
  auto pass = [&](std::size_t base, int n, std::size_t stride, auto take) {
    f.resize(n);
    for (int i = 0; i < nx_; ++i) {
      if (!take(i)) continue;
      for (int q = 0; q < n; ++q) f[q] = cells_[base + q * stride + i];
      distanceTransform1d(f, d, v, z);
      for (int q = 0; q < n; ++q) cells_[base + q * stride + i] = d[q];
    }
  };
  const std::size_t plane = static_cast<std::size_t>(nx_) * ny_;
  for (int j = 0; j < ny_; ++j)
    pass(static_cast<std::size_t>(j) * nx_, nz_, plane, [&](int i) { return column[static_cast<std::size_t>(j) * nx_ + i] != 0; });
  for (int k = 0; k < nz_; ++k) pass(k * plane, ny_, nx_, [&](int i) { return reached[i] != 0; });
  f.resize(nx_);
  const float half = 0.5f * static_cast<float>(voxel_size), cell = static_cast<float>(voxel_size), far = static_cast<float>(far_);
  for (int k = 0; k < nz_; ++k)
    for (int j = 0; j < ny_; ++j) {
      float* row = &cells_[index(0, j, k)];
      std::copy(row, row + nx_, f.begin());
      distanceTransform1d(f, d, v, z);
      for (int q = 0; q < nx_; ++q) row[q] = std::clamp(std::sqrt(d[q]) * cell - half, 0.0f, far);
    }
}

double DistanceField::at(int i, int j, int k) const {
  if (i < 0 || j < 0 || k < 0 || i >= nx_ || j >= ny_ || k >= nz_) return far_;
  return cells_[(static_cast<std::size_t>(k) * ny_ + j) * nx_ + i];
}

double DistanceField::distance(const Eigen::Vector3d& x, Eigen::Vector3d* gradient) const {
  if (gradient) gradient->setZero();
  if (cells_.empty()) return far_;
  // Cell centres sit at origin + (i + 0.5) * size.
  const Eigen::Vector3d c = (x - origin_) / size_ - Eigen::Vector3d::Constant(0.5);
  const int i = static_cast<int>(std::floor(c.x())), j = static_cast<int>(std::floor(c.y())),
            k = static_cast<int>(std::floor(c.z()));
  const double fx = c.x() - i, fy = c.y() - j, fz = c.z() - k;
  const bool inside = i >= 0 && j >= 0 && k >= 0 && i + 1 < nx_ && j + 1 < ny_ && k + 1 < nz_;
  // All eight corners inside the grid (nearly always): read them without bounds checks.
  const std::size_t sy = static_cast<std::size_t>(nx_), sz = sy * ny_;
  const float* p = inside ? &cells_[k * sz + j * sy + i] : nullptr;
  double r = 0;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();  // per cell unit
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const double v = p ? static_cast<double>(p[dz * sz + dy * sy + dx]) : at(i + dx, j + dy, k + dz);
        const double wx = dx ? fx : 1 - fx, wy = dy ? fy : 1 - fy, wz = dz ? fz : 1 - fz;
        r += wx * wy * wz * v;
        if (gradient) g += v * Eigen::Vector3d((dx ? 1 : -1) * wy * wz, wx * (dy ? 1 : -1) * wz, wx * wy * (dz ? 1 : -1));
      }
  if (gradient) *gradient = g / size_;
  return r;
}

}  // namespace voxcap

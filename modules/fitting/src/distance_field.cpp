#include "voxcap/fitting/distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace voxcap {

namespace {

// out[i] = min(out[i], in[i] + add) for i < n: the one operation of every pass below, over
// contiguous cells, in vector registers (AVX2 where the processor has it).
__attribute__((target_clones("avx2", "default"))) void minPlus(float* out, const float* in,
                                                               float add, int n) {
  for (int i = 0; i < n; ++i) out[i] = in[i] + add < out[i] ? in[i] + add : out[i];
}

}  // namespace

DistanceField::DistanceField(const std::vector<Eigen::Vector3f>& voxels, const VoxelGrid& grid,
                             double margin)
    : size_(grid.voxelSize()), far_(margin) {
  const double voxel_size = size_;
  if (voxels.empty() || !(voxel_size > 0)) return;
  std::vector<Eigen::Vector3i> occupied;
  occupied.reserve(voxels.size());
  for (const auto& p : voxels) occupied.push_back(grid.cellOf(p));
  Eigen::Vector3i lo = occupied[0], hi = lo;
  for (const Eigen::Vector3i& c : occupied) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  const int pad = static_cast<int>(std::ceil(margin / voxel_size));
  // Cell centres on the voxel centres as the cloud stores them (float, the lowest on each axis):
  // a query at a voxel reads exactly its cell. Tracking is sensitive to this at the 1e-7 m level
  // (docs/method.md, "The carving grid").
  Eigen::Vector3d lowest = voxels[0].cast<double>();
  for (const auto& p : voxels) lowest = lowest.cwiseMin(p.cast<double>());
  origin_ = lowest - Eigen::Vector3d::Constant((pad + 0.5) * voxel_size);
  lo -= Eigen::Vector3i::Constant(pad);
  nx_ = hi.x() - lo.x() + pad + 1;
  ny_ = hi.y() - lo.y() + pad + 1;
  nz_ = hi.z() - lo.z() + pad + 1;
  const float big = 1e10f;
  cells_.assign(static_cast<std::size_t>(nx_) * ny_ * nz_, big);
  auto index = [&](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * ny_ + j) * nx_ + i;
  };
  for (const Eigen::Vector3i& c : occupied) {
    const Eigen::Vector3i q = c - lo;
    cells_[index(q.x(), q.y(), q.z())] = 0;
  }
  // Squared distances in cells, one axis at a time: after the passes along z, y and x, a cell
  // holds min over voxels of dz^2 + dy^2 + dx^2. Only distances under the far bound matter (the
  // rest read as far), and those come from voxels fewer than `window` cells away along each axis,
  // so each pass is a min over a window of 2 * window + 1 cells (a truncated transform: exact where
  // it is under the bound, at least the bound elsewhere; the far bound less half a voxel is
  // (window + 0.5) cells at most). Each pass runs over contiguous rows of cells.
  const int window = static_cast<int>(std::floor((far_ + 0.5 * voxel_size) / voxel_size + 1e-9));
  const std::size_t plane = static_cast<std::size_t>(nx_) * ny_;
  std::vector<float> other(cells_.size(), big);
  for (int k = 0; k < nz_; ++k)  // along z: whole planes at a time
    for (int o = std::max(-window, -k); o <= std::min(window, nz_ - 1 - k); ++o)
      minPlus(&other[k * plane], &cells_[(k + o) * plane], static_cast<float>(o * o),
              static_cast<int>(plane));
  std::fill(cells_.begin(), cells_.end(), big);
  for (int k = 0; k < nz_; ++k)  // along y: rows of x at a time
    for (int j = 0; j < ny_; ++j)
      for (int o = std::max(-window, -j); o <= std::min(window, ny_ - 1 - j); ++o)
        minPlus(&cells_[index(0, j, k)], &other[index(0, j + o, k)], static_cast<float>(o * o),
                nx_);
  // Along x, then from the nearest centre to the nearest voxel's boundary: half a voxel less (a
  // cube's inscribed half-width; the carved surface lies between the last occupied and the first
  // empty centre), in metres, capped at the far bound.
  std::vector<float> row(nx_);
  const float half = 0.5f * static_cast<float>(voxel_size), cell = static_cast<float>(voxel_size),
              far = static_cast<float>(far_);
  for (std::size_t r = 0; r < cells_.size(); r += nx_) {
    std::fill(row.begin(), row.end(), big);
    for (int o = -std::min(window, nx_ - 1); o <= std::min(window, nx_ - 1); ++o) {
      const int lo = std::max(0, -o), hi = std::min(nx_, nx_ - o);
      minPlus(&row[lo], &cells_[r + lo + o], static_cast<float>(o * o), hi - lo);
    }
    for (int i = 0; i < nx_; ++i)
      cells_[r + i] = std::clamp(std::sqrt(row[i]) * cell - half, 0.0f, far);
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
  // Deep in the voxels all eight corners read 0, and so do the distance and its gradient.
  if (p && !(p[0] + p[1] + p[sy] + p[sy + 1] + p[sz] + p[sz + 1] + p[sz + sy] + p[sz + sy + 1] > 0))
    return 0.0;
  double r = 0;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();  // per cell unit
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const double v =
            p ? static_cast<double>(p[dz * sz + dy * sy + dx]) : at(i + dx, j + dy, k + dz);
        const double wx = dx ? fx : 1 - fx, wy = dy ? fy : 1 - fy, wz = dz ? fz : 1 - fz;
        r += wx * wy * wz * v;
        if (gradient)
          g += v * Eigen::Vector3d((dx ? 1 : -1) * wy * wz, wx * (dy ? 1 : -1) * wz,
                                   wx * wy * (dz ? 1 : -1));
      }
  if (gradient) *gradient = g / size_;
  return r;
}

}  // namespace voxcap

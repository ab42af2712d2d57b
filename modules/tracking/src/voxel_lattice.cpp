#include "voxcap/tracking/voxel_lattice.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace voxcap {
namespace {

struct Offset {
  int dx, dy, dz;
  float length;  // cells
};

// Every cell offset within `radius` cells, shortest first.
std::vector<Offset> offsetsWithin(int radius) {
  std::vector<Offset> out;
  for (int dz = -radius; dz <= radius; ++dz)
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx) {
        const float length = std::sqrt(static_cast<float>(dx * dx + dy * dy + dz * dz));
        if (length <= radius) out.push_back({dx, dy, dz, length});
      }
  std::stable_sort(out.begin(), out.end(), [](const Offset& a, const Offset& b) { return a.length < b.length; });
  return out;
}

// A point lies within half a cell's diagonal of its cell's centre (sqrt(3) / 2 cells).
constexpr float kHalfDiagonal = 0.8660254f;

}  // namespace

VoxelLattice::VoxelLattice(LabelledCloud::ConstPtr cloud, double voxel_size)
    : cloud_(std::move(cloud)), size_(static_cast<float>(voxel_size)) {
  if (!cloud_ || cloud_->empty() || !(voxel_size > 0)) return;
  Eigen::Vector3f lo = (*cloud_)[0].getVector3fMap(), hi = lo;
  for (const VoxelPoint& p : *cloud_) lo = lo.cwiseMin(p.getVector3fMap()), hi = hi.cwiseMax(p.getVector3fMap());
  origin_ = lo;
  nx_ = static_cast<int>(std::lround((hi.x() - lo.x()) / size_)) + 1;
  ny_ = static_cast<int>(std::lround((hi.y() - lo.y()) / size_)) + 1;
  nz_ = static_cast<int>(std::lround((hi.z() - lo.z()) / size_)) + 1;
  cells_.assign(static_cast<std::size_t>(nx_) * ny_ * nz_, -1);
  for (std::size_t n = 0; n < cloud_->size(); ++n) {
    const Eigen::Vector3f c = ((*cloud_)[n].getVector3fMap() - origin_) / size_;
    const Eigen::Vector3f r = c.array().round();
    if ((c - r).cwiseAbs().maxCoeff() > 0.25f)
      throw std::invalid_argument("VoxelLattice: point " + std::to_string(n) + " is not on the grid of " +
                                  std::to_string(voxel_size) + " m voxels");
    int& cell = cells_[(static_cast<std::size_t>(r.z()) * ny_ + static_cast<std::size_t>(r.y())) * nx_ +
                       static_cast<std::size_t>(r.x())];
    if (cell >= 0)
      throw std::invalid_argument("VoxelLattice: points " + std::to_string(cell) + " and " + std::to_string(n) +
                                  " share one " + std::to_string(voxel_size) + " m voxel");
    cell = static_cast<int>(n);
  }
}

int VoxelLattice::nearest(const Eigen::Vector3f& x, unsigned labels, float max_distance, float& squared) const {
  squared = 0;
  if (cells_.empty() || !x.allFinite()) return -1;
  // Offsets far enough for max_distance from anywhere in the query's cell, built once per radius.
  const int radius = static_cast<int>(std::ceil(max_distance / size_ + kHalfDiagonal));
  thread_local int cached_radius = -1;
  thread_local std::vector<Offset> offsets;
  if (radius != cached_radius) offsets = offsetsWithin(radius), cached_radius = radius;
  const Eigen::Vector3f c = (x - origin_) / size_;
  const int i = static_cast<int>(std::lround(c.x())), j = static_cast<int>(std::lround(c.y())),
            k = static_cast<int>(std::lround(c.z()));
  float best = max_distance * max_distance;
  int found = -1;
  for (const Offset& o : offsets) {
    // No centre at this offset or beyond is nearer than (length - half diagonal) cells.
    const float bound = std::max(0.0f, (o.length - kHalfDiagonal) * size_);
    if (bound * bound > best) break;
    const int a = i + o.dx, b = j + o.dy, d = k + o.dz;
    if (a < 0 || b < 0 || d < 0 || a >= nx_ || b >= ny_ || d >= nz_) continue;
    const int n = cells_[(static_cast<std::size_t>(d) * ny_ + b) * nx_ + a];
    if (n < 0 || (*cloud_)[n].label >= 32 || !(labels >> (*cloud_)[n].label & 1u)) continue;
    const float d2 = ((*cloud_)[n].getVector3fMap() - x).squaredNorm();
    if (d2 <= best) {
      if (d2 < best || found < 0 || n < found) found = n;  // ties: the lower index, whatever the order
      best = d2;
    }
  }
  squared = found >= 0 ? best : 0.0f;
  return found;
}

}  // namespace voxcap

#include "voxcap/tracking/voxel_lattice.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace voxcap {
namespace {

// A point lies within half a cell's diagonal of its cell's centre (sqrt(3) / 2 cells).
constexpr float kHalfDiagonal = 0.8660254f;

}  // namespace

VoxelLattice::VoxelLattice(LabelledCloud::ConstPtr cloud, double voxel_size, double reach)
    : cloud_(std::move(cloud)), size_(static_cast<float>(voxel_size)), reach_(static_cast<float>(reach)) {
  if (!cloud_ || cloud_->empty() || !(voxel_size > 0) || !(reach >= 0)) return;
  radius_ = static_cast<int>(std::ceil(reach_ / size_ + kHalfDiagonal));
  Eigen::Vector3f lo = (*cloud_)[0].getVector3fMap(), hi = lo;
  for (const VoxelPoint& p : *cloud_) lo = lo.cwiseMin(p.getVector3fMap()), hi = hi.cwiseMax(p.getVector3fMap());
  origin_ = lo - Eigen::Vector3f::Constant(radius_ * size_);
  nx_ = static_cast<int>(std::lround((hi.x() - lo.x()) / size_)) + 1 + 2 * radius_;
  ny_ = static_cast<int>(std::lround((hi.y() - lo.y()) / size_)) + 1 + 2 * radius_;
  nz_ = static_cast<int>(std::lround((hi.z() - lo.z()) / size_)) + 1 + 2 * radius_;
  cells_.assign(static_cast<std::size_t>(nx_) * ny_ * nz_, -1);
  for (std::size_t n = 0; n < cloud_->size(); ++n) {
    const VoxelPoint& p = (*cloud_)[n];
    const Eigen::Vector3f c = (p.getVector3fMap() - origin_) / size_;
    const Eigen::Vector3f r = c.array().round();
    if ((c - r).cwiseAbs().maxCoeff() > 0.25f)
      throw std::invalid_argument("VoxelLattice: point " + std::to_string(n) + " is not on the grid of " +
                                  std::to_string(voxel_size) + " m voxels");
    if (p.label >= 32) throw std::invalid_argument("VoxelLattice: point " + std::to_string(n) + " has label " +
                                                   std::to_string(p.label) + " (at most 31)");
    std::int32_t& cell = cells_[(static_cast<std::size_t>(r.z()) * ny_ + static_cast<std::size_t>(r.y())) * nx_ +
                                static_cast<std::size_t>(r.x())];
    if (cell >= 0)
      throw std::invalid_argument("VoxelLattice: points " + std::to_string(cell >> 5) + " and " + std::to_string(n) +
                                  " share one " + std::to_string(voxel_size) + " m voxel");
    cell = static_cast<std::int32_t>(n << 5 | p.label);
  }
  for (int dz = -radius_; dz <= radius_; ++dz)
    for (int dy = -radius_; dy <= radius_; ++dy)
      for (int dx = -radius_; dx <= radius_; ++dx) {
        const float length = std::sqrt(static_cast<float>(dx * dx + dy * dy + dz * dz));
        if (length <= radius_)
          offsets_.push_back({dx, dy, dz, (static_cast<std::ptrdiff_t>(dz) * ny_ + dy) * nx_ + dx, length});
      }
  std::stable_sort(offsets_.begin(), offsets_.end(), [](const Offset& a, const Offset& b) { return a.length < b.length; });
}

int VoxelLattice::nearest(const Eigen::Vector3f& x, unsigned labels, float max_distance, float& squared) const {
  squared = 0;
  if (cells_.empty() || !x.allFinite()) return -1;
  if (max_distance > reach_)
    throw std::invalid_argument("VoxelLattice: a query reaching " + std::to_string(max_distance) + " m, past the " +
                                std::to_string(reach_) + " m it was built for");
  const Eigen::Vector3f c = (x - origin_) / size_;
  if ((c.array() < -1e6f).any() || (c.array() > 1e6f).any()) return -1;  // far outside: nothing within reach
  const int i = static_cast<int>(std::lround(c.x())), j = static_cast<int>(std::lround(c.y())),
            k = static_cast<int>(std::lround(c.z()));
  // Inside the voxels' box (the grid less its empty border) no offset leaves the grid.
  const bool inner = i >= radius_ && j >= radius_ && k >= radius_ && i < nx_ - radius_ && j < ny_ - radius_ &&
                     k < nz_ - radius_;
  const std::int32_t* centre = inner ? &cells_[(static_cast<std::size_t>(k) * ny_ + j) * nx_ + i] : nullptr;
  float best = max_distance * max_distance;
  int found = -1;
  for (const Offset& o : offsets_) {
    // No centre at this offset or beyond is nearer than (length - half diagonal) cells.
    const float bound = std::max(0.0f, (o.length - kHalfDiagonal) * size_);
    if (bound * bound > best) break;
    std::int32_t cell;
    if (centre) {
      cell = centre[o.step];
    } else {
      const int a = i + o.dx, b = j + o.dy, d = k + o.dz;
      if (a < 0 || b < 0 || d < 0 || a >= nx_ || b >= ny_ || d >= nz_) continue;
      cell = cells_[(static_cast<std::size_t>(d) * ny_ + b) * nx_ + a];
    }
    if (cell < 0 || !(labels >> (cell & 31) & 1u)) continue;
    const int n = cell >> 5;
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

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

VoxelLattice::VoxelLattice(LabelledCloud::ConstPtr cloud, const VoxelGrid& grid, double reach)
    : cloud_(std::move(cloud)),
      grid_(grid),
      size_(static_cast<float>(grid.voxelSize())),
      reach_(static_cast<float>(reach)) {
  if (!cloud_ || cloud_->empty() || !(grid.voxelSize() > 0) || !(reach >= 0)) return;
  radius_ = static_cast<int>(std::ceil(reach_ / size_ + kHalfDiagonal));
  std::vector<Eigen::Vector3i> cells;
  cells.reserve(cloud_->size());
  for (const VoxelPoint& p : *cloud_) cells.push_back(grid.cellOf(p));
  Eigen::Vector3i lo = cells[0], hi = lo;
  for (const Eigen::Vector3i& c : cells) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  lo_ = lo - Eigen::Vector3i::Constant(radius_);
  nx_ = hi.x() - lo.x() + 1 + 2 * radius_;
  ny_ = hi.y() - lo.y() + 1 + 2 * radius_;
  nz_ = hi.z() - lo.z() + 1 + 2 * radius_;
  cells_.assign(static_cast<std::size_t>(nx_) * ny_ * nz_, -1);
  for (std::size_t n = 0; n < cloud_->size(); ++n) {
    const VoxelPoint& p = (*cloud_)[n];
    const Eigen::Vector3i r = cells[n] - lo_;
    if (p.label >= 32)
      throw std::invalid_argument("VoxelLattice: point " + std::to_string(n) + " has label " +
                                  std::to_string(p.label) + " (at most 31)");
    std::int32_t& cell =
        cells_[(static_cast<std::size_t>(r.z()) * ny_ + static_cast<std::size_t>(r.y())) * nx_ +
               static_cast<std::size_t>(r.x())];
    if (cell >= 0)
      throw std::invalid_argument("VoxelLattice: points " + std::to_string(cell >> 5) + " and " +
                                  std::to_string(n) + " share one " +
                                  std::to_string(grid.voxelSize()) + " m voxel");
    cell = static_cast<std::int32_t>(n << 5 | p.label);
  }
  for (int dz = -radius_; dz <= radius_; ++dz)
    for (int dy = -radius_; dy <= radius_; ++dy)
      for (int dx = -radius_; dx <= radius_; ++dx) {
        const float length = std::sqrt(static_cast<float>(dx * dx + dy * dy + dz * dz));
        if (length <= radius_)
          offsets_.push_back(
              {dx, dy, dz, (static_cast<std::ptrdiff_t>(dz) * ny_ + dy) * nx_ + dx, length});
      }
  std::stable_sort(offsets_.begin(), offsets_.end(),
                   [](const Offset& a, const Offset& b) { return a.length < b.length; });
}

int VoxelLattice::nearest(const Eigen::Vector3f& x, unsigned labels, float max_distance,
                          float& squared) const {
  squared = 0;
  if (cells_.empty() || !x.allFinite()) return -1;
  if (max_distance > reach_)
    throw std::invalid_argument("VoxelLattice: a query reaching " + std::to_string(max_distance) +
                                " m, past the " + std::to_string(reach_) + " m it was built for");
  const Eigen::Vector3i c = grid_.cellOf(x) - lo_;
  const int i = c.x(), j = c.y(), k = c.z();
  // Past the empty border every cell within reach is outside the voxels' box.
  if (i < 0 || j < 0 || k < 0 || i >= nx_ || j >= ny_ || k >= nz_) return -1;
  // Inside the voxels' box (the grid less its empty border) no offset leaves the grid.
  const bool inner = i >= radius_ && j >= radius_ && k >= radius_ && i < nx_ - radius_ &&
                     j < ny_ - radius_ && k < nz_ - radius_;
  const std::int32_t* centre =
      inner ? &cells_[(static_cast<std::size_t>(k) * ny_ + j) * nx_ + i] : nullptr;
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
      if (d2 < best || found < 0 || n < found)
        found = n;  // ties: the lower index, whatever the order
      best = d2;
    }
  }
  squared = found >= 0 ? best : 0.0f;
  return found;
}

}  // namespace voxcap

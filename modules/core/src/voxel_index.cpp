#include "voxcap/core/voxel_index.h"

#include <string>

#include "voxcap/core/error.h"

namespace voxcap {

VoxelIndex::VoxelIndex(const LabelledCloud& cloud, const VoxelGrid& grid, int pad) : grid_(grid) {
  std::vector<Eigen::Vector3i> cells;
  cells.reserve(cloud.size());
  for (const VoxelPoint& p : cloud) cells.push_back(grid.cellOf(p));
  build(cells, pad);
}

VoxelIndex::VoxelIndex(const std::vector<Eigen::Vector3f>& centres, const VoxelGrid& grid, int pad)
    : grid_(grid) {
  std::vector<Eigen::Vector3i> cells;
  cells.reserve(centres.size());
  for (const Eigen::Vector3f& p : centres) cells.push_back(grid.cellOf(p));
  build(cells, pad);
}

void VoxelIndex::build(const std::vector<Eigen::Vector3i>& cells, int pad) {
  if (pad < 1) pad = 1;
  const int n = static_cast<int>(cells.size());
  slot_of_.resize(n);
  if (n == 0) return;
  lo_ = cells[0];
  Eigen::Vector3i hi = lo_;
  for (const Eigen::Vector3i& c : cells) lo_ = lo_.cwiseMin(c), hi = hi.cwiseMax(c);
  lo_ -= Eigen::Vector3i::Constant(pad);
  dims_ = hi - lo_ + Eigen::Vector3i::Constant(pad + 1);
  sy_ = dims_.x();
  sz_ = sy_ * dims_.y();
  slots_.assign(static_cast<std::size_t>(sz_) * dims_.z(), -1);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3i q = cells[i] - lo_;
    slot_of_[i] = static_cast<std::size_t>(q.z() * sz_ + q.y() * sy_ + q.x());
    int& slot = slots_[slot_of_[i]];
    if (slot >= 0)
      throw Error("voxels " + std::to_string(slot) + " and " + std::to_string(i) +
                  " share one cell of the " + std::to_string(grid_.voxelSize()) +
                  " m grid: the cloud is not on this grid");
    slot = i;
  }
  int k = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) neighbours_[k++] = step(dx, dy, dz);
  faces_ = {step(1, 0, 0),  step(-1, 0, 0), step(0, 1, 0),
            step(0, -1, 0), step(0, 0, 1),  step(0, 0, -1)};
}

std::ptrdiff_t VoxelIndex::slotAt(const Eigen::Vector3d& p) const {
  if (slots_.empty()) return -1;
  const Eigen::Vector3i q = grid_.cellOf(p) - lo_;
  if ((q.array() < 0).any() || (q.array() >= dims_.array()).any()) return -1;
  return q.z() * sz_ + q.y() * sy_ + q.x();
}

int VoxelIndex::voxelAt(const Eigen::Vector3d& p) const {
  const std::ptrdiff_t slot = slotAt(p);
  return slot < 0 ? -1 : slots_[static_cast<std::size_t>(slot)];
}

}  // namespace voxcap

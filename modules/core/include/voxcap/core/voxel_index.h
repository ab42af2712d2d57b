#pragma once
// A voxel set on its grid (voxel_grid.h) as a dense array over the voxels' cells, with a border of
// `pad` empty cells: the voxel in a cell, or in any neighbour within the border, is one array read.
// For neighbourhood tests on carved voxels (connected components, voxel classes, junctions between
// labelled parts) and occupancy. Cells come from VoxelGrid::cellOf only.

#include <array>
#include <cstddef>
#include <vector>

#include "voxcap/core/voxel_grid.h"

namespace voxcap {

class VoxelIndex {
 public:
  // The voxels of `cloud` (or `centres`), each in the cell grid.cellOf gives. Throws voxcap::Error
  // when two share a cell (a cloud that is not on this grid). `pad` >= 1.
  VoxelIndex(const LabelledCloud& cloud, const VoxelGrid& grid, int pad = 1);
  VoxelIndex(const std::vector<Eigen::Vector3f>& centres, const VoxelGrid& grid, int pad = 1);

  std::size_t size() const { return slot_of_.size(); }
  // The array slot of voxel `voxel` (its index in the cloud).
  std::size_t slotOf(int voxel) const { return slot_of_[voxel]; }
  // The voxel (index in the cloud) in array slot `slot`, or -1 for an empty one.
  int voxelAt(std::size_t slot) const { return slots_[slot]; }
  // The slot of the cell holding point `p`, or -1 outside the array.
  std::ptrdiff_t slotAt(const Eigen::Vector3d& p) const;
  // The voxel whose cell holds point `p`, or -1 (none there, or outside the voxels' box).
  int voxelAt(const Eigen::Vector3d& p) const;
  // The slot offset of a step of (dx, dy, dz) cells; from a voxel's slot, steps up to `pad` cells
  // stay inside the array.
  std::ptrdiff_t step(int dx, int dy, int dz) const { return dz * sz_ + dy * sy_ + dx; }
  // Slot offsets of the 26 neighbours of a cell, and of its 6 face neighbours (+x, -x, +y, -y, +z,
  // -z).
  const std::array<std::ptrdiff_t, 26>& neighbours() const { return neighbours_; }
  const std::array<std::ptrdiff_t, 6>& faces() const { return faces_; }

 private:
  void build(const std::vector<Eigen::Vector3i>& cells, int pad);

  VoxelGrid grid_;
  Eigen::Vector3i lo_ = Eigen::Vector3i::Zero();    // the cell at slot 0
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();  // of the array, border included
  std::ptrdiff_t sy_ = 0, sz_ = 0;
  std::vector<int> slots_;
  std::vector<std::size_t> slot_of_;
  std::array<std::ptrdiff_t, 26> neighbours_{};
  std::array<std::ptrdiff_t, 6> faces_{};
};

}  // namespace voxcap

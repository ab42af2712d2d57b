#pragma once
// A voxel cloud on its own grid as a dense array over the voxels' box, with a border of one empty
// cell: the voxel in a cell, or in any of its 26 neighbours, is one array read. For neighbourhood
// tests on carved voxels (connected components, junctions between labelled parts). Cells count
// from the first voxel's centre: the carver's centres lie half a cell off the multiples of the
// size, where rounding p / size is a coin toss (some neighbours came out two cells apart).

#include <array>
#include <cstddef>
#include <vector>

#include "voxcap/core/voxel_point.h"

namespace voxcap {

class VoxelCells {
 public:
  // `cloud` must not be empty; its voxels lie on one grid of `voxel_size` metres.
  VoxelCells(const LabelledCloud& cloud, double voxel_size);

  // The array index of the cell holding `p` (a voxel of the cloud, or a point inside their box).
  std::size_t cellOf(const Eigen::Vector3d& p) const { return flat(gridCell(p)); }
  std::size_t cellOf(int voxel) const { return cell_of_[voxel]; }
  // The voxel (index in the cloud) in array cell `cell`, or -1 for an empty one.
  int voxelAt(std::size_t cell) const { return grid_[cell]; }
  // Array offsets of the 26 neighbours of a cell; adding one to a voxel's cell stays inside.
  const std::array<std::ptrdiff_t, 26>& neighbours() const { return neighbours_; }

 private:
  Eigen::Vector3i gridCell(const Eigen::Vector3d& p) const;  // counted from the first voxel
  std::size_t flat(const Eigen::Vector3i& cell) const;       // its array index

  Eigen::Vector3d origin_;
  double size_;
  Eigen::Vector3i lo_;  // the cell at array index 0
  std::ptrdiff_t sy_ = 0, sz_ = 0;
  std::vector<int> grid_;
  std::vector<std::size_t> cell_of_;
  std::array<std::ptrdiff_t, 26> neighbours_{};
};

}  // namespace voxcap

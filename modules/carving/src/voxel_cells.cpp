#include "voxcap/carving/voxel_cells.h"

#include <cmath>

namespace voxcap {

VoxelCells::VoxelCells(const LabelledCloud& cloud, double voxel_size)
    : origin_(cloud[0].x, cloud[0].y, cloud[0].z), size_(voxel_size) {
  const int n = static_cast<int>(cloud.size());
  std::vector<Eigen::Vector3i> cells(n);
  lo_ = Eigen::Vector3i::Zero();
  Eigen::Vector3i hi = lo_;
  for (int i = 0; i < n; ++i) {
    cells[i] = gridCell(Eigen::Vector3d(cloud[i].x, cloud[i].y, cloud[i].z));
    lo_ = lo_.cwiseMin(cells[i]), hi = hi.cwiseMax(cells[i]);
  }
  lo_ -= Eigen::Vector3i::Ones();
  const Eigen::Vector3i dims = hi - lo_ + Eigen::Vector3i::Constant(2);
  sy_ = dims.x();
  sz_ = sy_ * dims.y();
  grid_.assign(static_cast<std::size_t>(sz_) * dims.z(), -1);
  cell_of_.resize(n);
  for (int i = 0; i < n; ++i) {
    cell_of_[i] = flat(cells[i]);
    grid_[cell_of_[i]] = i;
  }
  int k = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) neighbours_[k++] = dz * sz_ + dy * sy_ + dx;
}

Eigen::Vector3i VoxelCells::gridCell(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = (p - origin_) / size_;
  return Eigen::Vector3i(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())), static_cast<int>(std::lround(q.z())));
}

std::size_t VoxelCells::flat(const Eigen::Vector3i& cell) const {
  const Eigen::Vector3i q = cell - lo_;
  return static_cast<std::size_t>(q.z() * sz_ + q.y() * sy_ + q.x());
}

}  // namespace voxcap

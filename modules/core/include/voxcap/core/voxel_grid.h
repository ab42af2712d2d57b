#pragma once
// The carving grid: cubic voxels of one size over the capture volume, stored in blocks of kBlock^3
// voxels so that carving can accept or reject a whole block at once (coarse to fine). `carve.sfs`
// hands it on with every cloud (CloudPayload::grid), and every consumer of the voxels indexes them
// through cellOf, the one rounding rule.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "voxcap/core/camera.h"
#include "voxcap/core/voxel_point.h"

namespace voxcap {

class VoxelGrid {
 public:
  static constexpr int kBlock = 8;  // voxels per block edge

  VoxelGrid() = default;
  // Covers `volume` (metres) with voxels of edge `voxel_size`; the voxel count per axis is rounded
  // up to whole blocks, so the grid may reach slightly past volume.max. Throws voxcap::Error for a
  // size that is not positive.
  VoxelGrid(const Box3d& volume, double voxel_size);

  // The grid whose cell centres are `centres` (voxels that were not carved here: tests, PCD files),
  // counted from the first centre; an empty set gives one block at the origin.
  static VoxelGrid around(const std::vector<Eigen::Vector3f>& centres, double voxel_size);
  static VoxelGrid around(const LabelledCloud& cloud, double voxel_size);

  double voxelSize() const { return voxel_size_; }
  const Eigen::Vector3d& origin() const { return origin_; }  // min corner of voxel (0,0,0)
  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  Eigen::Vector3i dims() const { return Eigen::Vector3i(n_[0], n_[1], n_[2]); }
  std::int64_t voxelCount() const { return static_cast<std::int64_t>(n_[0]) * n_[1] * n_[2]; }
  int blocksX() const { return n_[0] / kBlock; }
  int blocksY() const { return n_[1] / kBlock; }
  int blocksZ() const { return n_[2] / kBlock; }
  int blockCount() const { return blocksX() * blocksY() * blocksZ(); }

  // The cell holding point `p`: floor((p - origin) / size) on each axis. A voxel centre lies half a
  // cell from every face of its own cell, so float rounding of the centres never moves it to
  // another. Points outside the grid get cells outside [0, dims).
  template <typename Derived>
  Eigen::Vector3i cellOf(const Eigen::MatrixBase<Derived>& p) const {
    return cellOfPoint(Eigen::Vector3d(p.template cast<double>()));
  }
  Eigen::Vector3i cellOf(const VoxelPoint& p) const {
    return cellOfPoint(Eigen::Vector3d(p.x, p.y, p.z));
  }
  bool contains(const Eigen::Vector3i& cell) const {
    return (cell.array() >= 0).all() && cell.x() < n_[0] && cell.y() < n_[1] && cell.z() < n_[2];
  }

  // Centre of voxel (i, j, k).
  Eigen::Vector3d centre(int i, int j, int k) const {
    return origin_ + voxel_size_ * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
  }
  Eigen::Vector3d centre(const Eigen::Vector3i& c) const { return centre(c.x(), c.y(), c.z()); }
  // Voxel coordinates of the v-th voxel (0 .. kBlock^3-1) of block b, in block-major order.
  void voxelOfBlock(int b, int v, int& i, int& j, int& k) const;

  bool operator==(const VoxelGrid& o) const {
    return origin_ == o.origin_ && voxel_size_ == o.voxel_size_ && n_[0] == o.n_[0] &&
           n_[1] == o.n_[1] && n_[2] == o.n_[2];
  }
  bool operator!=(const VoxelGrid& o) const { return !(*this == o); }

 private:
  Eigen::Vector3i cellOfPoint(const Eigen::Vector3d& p) const;

  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double voxel_size_ = 0.02;
  int n_[3] = {0, 0, 0};
};

// What a grid may cost: cells, and bytes at `bytes_per_cell` (0: cells only).
struct GridLimit {
  double max_cells = 2147483647.0;  // every cell index and count fits an int
  double bytes_per_cell = 0.0;
  double max_bytes = 0.0;
};

// Whether a grid of `cell` metres over `volume` stays within `limit`, computed before anything is
// allocated. Throws voxcap::Error naming the grid's size in cells (and bytes) and the two things to
// change: the rig's `volume`, or `cell_option` (what sets the cell size, e.g. "carve.sfs
// voxel_size").
void requireGridFits(const Box3d& volume, double cell, const GridLimit& limit,
                     const std::string& cell_option);

// The capture volume: rig.yaml's `volume` if given, else the region seen by every camera, clipped
// to 0 <= z <= 2.5 m (dataset spec). Throws voxcap::Error if no region is seen by all cameras.
Box3d captureVolume(const Rig& rig);

}  // namespace voxcap

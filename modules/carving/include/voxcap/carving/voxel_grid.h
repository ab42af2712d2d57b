#pragma once
// A regular grid of cubic voxels over the capture volume, stored in blocks of kBlock^3 voxels so
// that carving can accept or reject a whole block at once (coarse-to-fine).

#include <Eigen/Core>
#include <cstdint>

#include "voxcap/core/camera.h"

namespace voxcap {

class VoxelGrid {
 public:
  static constexpr int kBlock = 8;  // voxels per block edge

  VoxelGrid() = default;
  // Covers `volume` (metres) with voxels of edge `voxel_size`; the voxel count per axis is rounded up
  // to whole blocks, so the grid may reach slightly past volume.max.
  VoxelGrid(const Box3d& volume, double voxel_size);

  double voxelSize() const { return voxel_size_; }
  const Eigen::Vector3d& origin() const { return origin_; }  // min corner of voxel (0,0,0)
  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  std::int64_t voxelCount() const { return static_cast<std::int64_t>(n_[0]) * n_[1] * n_[2]; }
  int blocksX() const { return n_[0] / kBlock; }
  int blocksY() const { return n_[1] / kBlock; }
  int blocksZ() const { return n_[2] / kBlock; }
  int blockCount() const { return blocksX() * blocksY() * blocksZ(); }

  // Centre of voxel (i, j, k).
  Eigen::Vector3d centre(int i, int j, int k) const {
    return origin_ + voxel_size_ * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
  }
  // Voxel coordinates of the v-th voxel (0 .. kBlock^3-1) of block b, in block-major order.
  void voxelOfBlock(int b, int v, int& i, int& j, int& k) const;

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double voxel_size_ = 0.02;
  int n_[3] = {0, 0, 0};
};

// The capture volume: rig.yaml's `volume` if given, else the region seen by every camera, clipped
// to 0 <= z <= 2.5 m (dataset spec). Throws voxcap::Error if no region is seen by all cameras.
Box3d captureVolume(const Rig& rig);

}  // namespace voxcap

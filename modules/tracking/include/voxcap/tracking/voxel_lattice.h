#pragma once
// Nearest-voxel queries on the voxels' own grid, for the limb ICP's correspondences
// (LatticeCorrespondenceEstimation, limb_icp.h). Carved voxels are the centres of one grid's cells,
// so the voxel nearest a point is found by visiting the cells around it in order of their offset's
// length, stopping once no farther cell can hold a nearer centre: exact, like a k-d tree, without
// building one per frame and in a few dozen array reads per query where the nearest voxel is near.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "voxcap/core/voxel_grid.h"

namespace voxcap {

class VoxelLattice {
 public:
  // `cloud`: voxel centres on `grid` (as carved), labels under 32; throws std::invalid_argument for
  // two in one cell or a larger label. `reach`: the farthest any query will look, in metres.
  VoxelLattice(LabelledCloud::ConstPtr cloud, const VoxelGrid& grid, double reach = 0.08);

  // The index in cloud() of the voxel nearest x among those whose label l has bit l set in
  // `labels`, no farther than `max_distance` metres (at most the reach); -1 if none. `squared`: its
  // squared distance.
  int nearest(const Eigen::Vector3f& x, unsigned labels, float max_distance, float& squared) const;

  const LabelledCloud::ConstPtr& cloud() const { return cloud_; }

 private:
  struct Offset {
    int dx, dy, dz;
    std::ptrdiff_t step;  // the same offset in cells_
    float length;         // cells
  };
  LabelledCloud::ConstPtr cloud_;
  VoxelGrid grid_;
  Eigen::Vector3i lo_ = Eigen::Vector3i::Zero();  // the grid cell at cells_[0]
  float size_ = 0, reach_ = 0;
  int radius_ = 0;  // cells: the offsets reach
  int nx_ = 0, ny_ = 0, nz_ = 0;
  // Per cell: (index in cloud_) * 32 + label, or -1 for empty; x fastest. The grid has `radius_`
  // empty cells around the voxels, so a query within the voxels' box reads no cell out of it.
  std::vector<std::int32_t> cells_;
  std::vector<Offset> offsets_;  // within radius_, shortest first
};

}  // namespace voxcap

#pragma once
// Distance from any point to the nearest occupied voxel (0 inside the voxels), on a dense grid
// around a voxel set: the exact Euclidean distance transform up to a far bound (three 1-D passes,
// each a min over a window of cells; distance_field.cpp), read back with trilinear interpolation.
// The distance is to the voxel's boundary, not its centre: the nearest centre's distance less half
// a voxel (0 within half a voxel of a centre), so that a surface sampled where the subject's
// surface is (between the last occupied and the first empty centre) reads about 0, not half a
// voxel. Used by the articulated fit (articulated_fit.h) to ask "is this model point on the
// subject?".

#include <Eigen/Core>
#include <vector>

#include "voxcap/core/voxel_grid.h"

namespace voxcap {

class DistanceField {
 public:
  // `voxels`: voxel centres on `grid`. The field's cells are the grid's, over the voxels' cells
  // grown by `margin` metres; outside them the distance is `margin` (a far bound, not exact).
  DistanceField(const std::vector<Eigen::Vector3f>& voxels, const VoxelGrid& grid,
                double margin = kDefaultMargin);

  // The far bound by default, metres: farther than any fit looks for voxels.
  static constexpr double kDefaultMargin = 0.16;

  // Metres; trilinear between cell centres. With `gradient`, also the interpolant's gradient
  // there (zero outside the grid, where the distance is the constant far bound).
  double distance(const Eigen::Vector3d& x, Eigen::Vector3d* gradient = nullptr) const;
  bool empty() const { return cells_.empty(); }

 private:
  double at(int i, int j, int k) const;
  Eigen::Vector3d origin_;  // min corner of the field's cell (0, 0, 0)
  double size_ = 0, far_ = 0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<float> cells_;  // metres, x fastest
};

}  // namespace voxcap

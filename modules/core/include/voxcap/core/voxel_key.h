#pragma once
// A hashable key for the grid cell of a point, for sparse voxel look-ups (neighbour tests, occupancy).

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace voxcap {

// The cell of `p` on a grid of `size` metres (centres at multiples of size), offset by (dx, dy, dz)
// cells. Unique for |cell index| < 100000 on every axis.
inline std::int64_t voxelKey(const Eigen::Vector3d& p, double size, int dx = 0, int dy = 0, int dz = 0) {
  const std::int64_t x = std::llround(p.x() / size) + dx, y = std::llround(p.y() / size) + dy,
                     z = std::llround(p.z() / size) + dz;
  return ((x + 100000) * 200003 + (y + 100000)) * 200003 + (z + 100000);
}

}  // namespace voxcap

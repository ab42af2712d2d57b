#include "voxcap/carving/components.h"

#include <cmath>
#include <vector>

namespace voxcap {

LabelledCloud largestComponent(const LabelledCloud& cloud, double voxel_size) {
  LabelledCloud out;
  out.header = cloud.header;
  const int n = static_cast<int>(cloud.size());
  if (n == 0) return out;
  // Cells counted from the first voxel's centre (the carver's centres lie half a cell off the
  // multiples of the size, where rounding p / size would be a coin toss), on a dense grid over
  // their box with a border of one empty cell: a neighbour is one array read.
  std::vector<Eigen::Vector3i> cell(n);
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(1 << 30), hi = -lo;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) cell[i][k] = static_cast<int>(std::lround((cloud[i].data[k] - cloud[0].data[k]) / voxel_size));
    lo = lo.cwiseMin(cell[i]), hi = hi.cwiseMax(cell[i]);
  }
  lo -= Eigen::Vector3i::Ones();
  const Eigen::Vector3i dims = hi - lo + Eigen::Vector3i::Constant(2);
  const std::size_t sx = 1, sy = static_cast<std::size_t>(dims.x()), sz = sy * dims.y();
  auto at = [&](const Eigen::Vector3i& c) {
    const Eigen::Vector3i q = c - lo;
    return q.z() * sz + q.y() * sy + q.x() * sx;
  };
  std::vector<int> grid(sz * dims.z(), -1);  // voxel index per cell, -1: empty
  for (int i = 0; i < n; ++i) grid[at(cell[i])] = i;
  std::vector<std::ptrdiff_t> offsets;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) offsets.push_back(dz * static_cast<std::ptrdiff_t>(sz) + dy * static_cast<std::ptrdiff_t>(sy) + dx);
  // Flood fill from every unvisited voxel; component ids in `component`.
  std::vector<int> component(n, -1), size;
  std::vector<std::size_t> stack;
  for (int seed = 0; seed < n; ++seed) {
    if (component[seed] >= 0) continue;
    const int id = static_cast<int>(size.size());
    size.push_back(0);
    component[seed] = id;
    stack.push_back(at(cell[seed]));
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      ++size[id];
      for (const std::ptrdiff_t o : offsets) {
        const int j = grid[c + o];
        if (j < 0 || component[j] >= 0) continue;
        component[j] = id;
        stack.push_back(c + o);
      }
    }
  }
  int best = 0;
  for (int id = 1; id < static_cast<int>(size.size()); ++id)
    if (size[id] > size[best]) best = id;
  out.reserve(size[best]);
  for (int i = 0; i < n; ++i)
    if (component[i] == best) out.push_back(cloud[i]);
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  out.is_dense = true;
  return out;
}

}  // namespace voxcap

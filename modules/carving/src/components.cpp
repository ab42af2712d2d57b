#include "voxcap/carving/components.h"

#include <unordered_map>
#include <vector>

#include "voxcap/core/voxel_key.h"

namespace voxcap {

LabelledCloud largestComponent(const LabelledCloud& cloud, double voxel_size) {
  const int n = static_cast<int>(cloud.size());
  std::unordered_map<std::int64_t, int> index;
  index.reserve(cloud.size());
  // Cells counted from the first voxel's centre: the carver's centres lie half a cell off the
  // multiples of the size, where rounding p / size would be a coin toss.
  std::vector<Eigen::Vector3d> at(n);
  const Eigen::Vector3d origin = n ? Eigen::Vector3d(cloud[0].x, cloud[0].y, cloud[0].z) : Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    at[i] = Eigen::Vector3d(cloud[i].x, cloud[i].y, cloud[i].z) - origin;
    index.emplace(voxelKey(at[i], voxel_size), i);
  }
  // Flood fill from every unvisited voxel; component ids in `component`.
  std::vector<int> component(n, -1), size, stack;
  for (int seed = 0; seed < n; ++seed) {
    if (component[seed] >= 0) continue;
    const int id = static_cast<int>(size.size());
    size.push_back(0);
    component[seed] = id;
    stack.push_back(seed);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      ++size[id];
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const auto it = index.find(voxelKey(at[i], voxel_size, dx, dy, dz));
            if (it == index.end() || component[it->second] >= 0) continue;
            component[it->second] = id;
            stack.push_back(it->second);
          }
    }
  }
  LabelledCloud out;
  out.header = cloud.header;
  if (size.empty()) return out;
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

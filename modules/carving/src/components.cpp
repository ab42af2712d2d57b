#include "voxcap/carving/components.h"

#include <vector>

#include "voxcap/core/voxel_index.h"

namespace voxcap {

std::vector<int> componentIds(const LabelledCloud& cloud, const VoxelGrid& grid,
                              std::vector<int>* sizes) {
  const int n = static_cast<int>(cloud.size());
  std::vector<int> component(n, -1), size;
  if (n > 0) {
    const VoxelIndex cells(cloud, grid);
    // Flood fill from every unvisited voxel.
    std::vector<std::size_t> stack;
    for (int seed = 0; seed < n; ++seed) {
      if (component[seed] >= 0) continue;
      const int id = static_cast<int>(size.size());
      size.push_back(0);
      component[seed] = id;
      stack.push_back(cells.slotOf(seed));
      while (!stack.empty()) {
        const std::size_t c = stack.back();
        stack.pop_back();
        ++size[id];
        for (const std::ptrdiff_t o : cells.neighbours()) {
          const int j = cells.voxelAt(c + o);
          if (j < 0 || component[j] >= 0) continue;
          component[j] = id;
          stack.push_back(c + o);
        }
      }
    }
  }
  if (sizes) *sizes = std::move(size);
  return component;
}

LabelledCloud largestComponent(const LabelledCloud& cloud, const VoxelGrid& grid) {
  LabelledCloud out;
  out.header = cloud.header;
  if (cloud.empty()) return out;
  std::vector<int> size;
  const std::vector<int> component = componentIds(cloud, grid, &size);
  int best = 0;
  for (int id = 1; id < static_cast<int>(size.size()); ++id)
    if (size[id] > size[best]) best = id;
  out.reserve(size[best]);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (component[i] == best) out.push_back(cloud[i]);
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  out.is_dense = true;
  return out;
}

}  // namespace voxcap

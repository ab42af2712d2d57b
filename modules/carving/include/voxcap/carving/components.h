#pragma once
// Connected components of a voxel cloud (26-neighbours on its grid). A visual hull from few cameras
// holds phantom volumes where every camera's silhouette covers empty space: four cameras on the
// diagonals, two feet apart give two phantom blobs between them, turned 90 degrees. Most are
// islands; keeping the subject's own component removes them.

#include <vector>

#include "voxcap/core/voxel_grid.h"

namespace voxcap {

// Each voxel's 26-connected component on `grid` (ids 0, 1, ... in the order of their first voxel);
// `sizes`, if given, gets each component's voxel count.
std::vector<int> componentIds(const LabelledCloud& cloud, const VoxelGrid& grid,
                              std::vector<int>* sizes = nullptr);

// The points of `cloud` in its largest 26-connected component on `grid`, in their order.
LabelledCloud largestComponent(const LabelledCloud& cloud, const VoxelGrid& grid);

}  // namespace voxcap

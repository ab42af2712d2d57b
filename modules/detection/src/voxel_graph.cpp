#include "voxcap/detection/voxel_graph.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <utility>

namespace voxcap {

VoxelGraph::VoxelGraph(const LabelledCloud& cloud, const VoxelGrid& grid)
    : index_(cloud, grid), voxel_size_(grid.voxelSize()) {
  centres_.reserve(cloud.size());
  slot_.reserve(cloud.size());
  for (std::size_t v = 0; v < cloud.size(); ++v) {
    centres_.emplace_back(cloud[v].x, cloud[v].y, cloud[v].z);
    slot_.push_back(index_.slotOf(static_cast<int>(v)));
  }
  // The neighbours' offsets in the index's order, and each step's length from the cell offsets.
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const std::ptrdiff_t offset = index_.step(dx, dy, dz);
        for (int k = 0; k < 26; ++k)
          if (index_.neighbours()[k] == offset)
            step_length_[k] =
                voxel_size_ * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
      }
}

void VoxelGraph::lowerFrom(const std::vector<int>& sources, std::vector<double>& distance,
                           double limit, std::vector<int>* parent) const {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (int s : sources) {
    distance[s] = 0.0;
    if (parent) (*parent)[s] = -1;
    open.emplace(0.0, s);
  }
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > distance[v]) continue;  // a stale entry
    for (int k = 0; k < 26; ++k) {
      const int w = index_.voxelAt(slot_[v] + index_.neighbours()[k]);
      if (w < 0) continue;
      const double dw = d + step_length_[k];
      if (dw < distance[w] && dw <= limit) {
        distance[w] = dw;
        if (parent) (*parent)[w] = v;
        open.emplace(dw, w);
      }
    }
  }
}

std::vector<double> VoxelGraph::distancesFrom(const std::vector<int>& sources, double limit) const {
  std::vector<double> distance(size(), kUnreached);
  lowerFrom(sources, distance, limit);
  return distance;
}

std::vector<VoxelGraph::Peak> VoxelGraph::peaks(const std::vector<double>& value,
                                                double min_prominence) const {
  // Voxels from the highest down; each joins the components of its neighbours seen already. Where
  // two components meet, the one with the lower peak ends there: its prominence is its peak's
  // height above this voxel.
  // Sorted as (-value, voxel) pairs: highest first, ties by index, without an indirect compare.
  std::vector<std::pair<double, int>> sorted;
  sorted.reserve(size());
  for (std::size_t v = 0; v < size(); ++v)
    if (std::isfinite(value[v])) sorted.emplace_back(-value[v], static_cast<int>(v));
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> order(sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) order[i] = sorted[i].second;
  std::vector<int> root(size(), -1), peak_of(size(), -1);
  auto find = [&](int v) {
    while (root[v] != v) v = root[v] = root[root[v]];
    return v;
  };
  std::vector<Peak> out;
  for (int v : order) {
    root[v] = v;
    peak_of[v] = v;
    for (std::ptrdiff_t step : index_.neighbours()) {
      const int w = index_.voxelAt(slot_[v] + step);
      if (w < 0 || root[w] < 0) continue;
      const int a = find(v), b = find(w);
      if (a == b) continue;
      // The lower of the two peaks ends here.
      const bool a_higher = value[peak_of[a]] > value[peak_of[b]] ||
                            (value[peak_of[a]] == value[peak_of[b]] && peak_of[a] < peak_of[b]);
      const int keep = a_higher ? a : b, end = a_higher ? b : a;
      const double prominence = value[peak_of[end]] - value[v];
      if (prominence >= min_prominence) out.push_back({peak_of[end], prominence});
      root[end] = keep;
    }
  }
  if (!order.empty()) {
    // The highest peak never ends: its prominence is its height above the lowest voxel.
    const double height = value[order.front()] - value[order.back()];
    if (height >= min_prominence) out.push_back({order.front(), height});
  }
  std::sort(out.begin(), out.end(),
            [&](const Peak& a, const Peak& b) { return value[a.voxel] > value[b.voxel]; });
  return out;
}

std::vector<int> VoxelGraph::depths() const {
  std::vector<int> depth(size(), -1);
  std::queue<int> open;
  for (std::size_t v = 0; v < size(); ++v)
    for (std::ptrdiff_t face : index_.faces())
      if (index_.voxelAt(slot_[v] + face) < 0) {
        depth[v] = 0;
        open.push(static_cast<int>(v));
        break;
      }
  while (!open.empty()) {
    const int v = open.front();
    open.pop();
    for (std::ptrdiff_t step : index_.neighbours()) {
      const int w = index_.voxelAt(slot_[v] + step);
      if (w >= 0 && depth[w] < 0) {
        depth[w] = depth[v] + 1;
        open.push(w);
      }
    }
  }
  return depth;
}

}  // namespace voxcap

#include "voxcap/detection/voxel_graph.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <utility>

#include "voxcap/core/voxel_index.h"

namespace voxcap {

VoxelGraph::VoxelGraph(const LabelledCloud& cloud, const VoxelGrid& grid)
    : voxel_size_(grid.voxelSize()) {
  const VoxelIndex index(cloud, grid);
  // Each neighbour offset's step length, from its cell offsets.
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const std::ptrdiff_t offset = index.step(dx, dy, dz);
        for (int k = 0; k < 26; ++k)
          if (index.neighbours()[k] == offset)
            step_length_[k] =
                voxel_size_ * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
      }
  const std::size_t n = cloud.size();
  centres_.reserve(n);
  surface_.assign(n, false);
  first_edge_.reserve(n + 1);
  neighbour_.reserve(26 * n);
  step_.reserve(26 * n);
  for (std::size_t v = 0; v < n; ++v) {
    centres_.emplace_back(cloud[v].x, cloud[v].y, cloud[v].z);
    const std::size_t slot = index.slotOf(static_cast<int>(v));
    first_edge_.push_back(static_cast<int>(neighbour_.size()));
    for (int k = 0; k < 26; ++k) {
      const int w = index.voxelAt(slot + index.neighbours()[k]);
      if (w < 0) continue;
      neighbour_.push_back(w);
      step_.push_back(static_cast<std::uint8_t>(k));
    }
    for (std::ptrdiff_t face : index.faces())
      if (index.voxelAt(slot + face) < 0) {
        surface_[v] = true;
        break;
      }
  }
  first_edge_.push_back(static_cast<int>(neighbour_.size()));
}

void VoxelGraph::lowerFrom(const std::vector<int>& sources, std::vector<double>& distance,
                           double limit, std::vector<int>* parent) const {
  // Dijkstra with a bucket queue (Dial's): bucket k holds the voxels lowered to a distance in
  // [k, k + 1) voxel sizes. No step is shorter than a voxel, so a voxel of bucket k lowers only
  // voxels of later buckets and every voxel of bucket k is settled when its turn comes: the
  // distances are a priority queue's. No step is longer than sqrt(3) voxels, so four buckets in
  // a ring hold every voxel not yet settled. A voxel lowered again (in floating point, into the
  // bucket being emptied) is expanded again.
  constexpr int kRing = 4;
  const double width = voxel_size_;
  std::array<std::vector<std::pair<double, int>>, kRing> bucket;
  std::size_t pending = 0;
  auto bucketOf = [&](double d) { return static_cast<long>(d / width); };
  // Where two paths reach a voxel at the same distance, its parent is the one a priority queue of
  // (distance, voxel) settles first: the nearer, then the lower index.
  std::vector<char> lowered_here;
  if (parent) lowered_here.assign(size(), 0);
  for (int s : sources) {
    distance[s] = 0.0;
    if (parent) (*parent)[s] = -1, lowered_here[s] = 1;
    bucket[0].emplace_back(0.0, s);
    ++pending;
  }
  for (long k = 0; pending > 0; ++k) {
    std::vector<std::pair<double, int>>& here = bucket[k % kRing];
    for (std::size_t i = 0; i < here.size(); ++i) {
      const auto [d, v] = here[i];
      --pending;
      if (d > distance[v]) continue;  // a stale entry
      for (int e = first_edge_[v]; e < first_edge_[v + 1]; ++e) {
        const int w = neighbour_[e];
        const double dw = d + step_length_[step_[e]];
        if (dw > limit) continue;
        if (dw < distance[w]) {
          distance[w] = dw;
          if (parent) (*parent)[w] = v, lowered_here[w] = 1;
          const long b = std::max(k, bucketOf(dw));
          bucket[b % kRing].emplace_back(dw, w);
          ++pending;
        } else if (parent && dw == distance[w] && lowered_here[w]) {
          const int p = (*parent)[w];
          if (p >= 0 && (d < distance[p] || (d == distance[p] && v < p))) (*parent)[w] = v;
        }
      }
    }
    here.clear();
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
    int a = v;  // the root of v's component, kept through the unions below
    for (int e = first_edge_[v]; e < first_edge_[v + 1]; ++e) {
      const int w = neighbour_[e];
      if (root[w] < 0) continue;
      const int b = find(w);
      if (a == b) continue;
      // The lower of the two peaks ends here.
      const bool a_higher = value[peak_of[a]] > value[peak_of[b]] ||
                            (value[peak_of[a]] == value[peak_of[b]] && peak_of[a] < peak_of[b]);
      const int keep = a_higher ? a : b, end = a_higher ? b : a;
      const double prominence = value[peak_of[end]] - value[v];
      if (prominence >= min_prominence) out.push_back({peak_of[end], prominence});
      root[end] = keep;
      a = keep;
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
    if (surface_[v]) {
      depth[v] = 0;
      open.push(static_cast<int>(v));
    }
  while (!open.empty()) {
    const int v = open.front();
    open.pop();
    for (int e = first_edge_[v]; e < first_edge_[v + 1]; ++e) {
      const int w = neighbour_[e];
      if (depth[w] < 0) {
        depth[w] = depth[v] + 1;
        open.push(w);
      }
    }
  }
  return depth;
}

}  // namespace voxcap

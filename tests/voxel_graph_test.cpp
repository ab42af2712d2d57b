#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <queue>
#include <random>
#include <tuple>

#include "scene.h"
#include "voxcap/detection/voxel_graph.h"

using namespace voxcap;

namespace {

VoxelPoint at(int i, int j, int k) {
  return VoxelPoint(0.02f * i + 0.01f, 0.02f * j + 0.01f, 0.02f * k + 0.01f);
}

}  // namespace

TEST_CASE("geodesic distances follow the voxels round a bend, not across the gap", "[detection]") {
  // An L of 2 cm voxels, one voxel thick: 20 along x, then 19 more along y from its end. The two
  // ends are 0.38 m apart each way from the corner; 26-neighbours cut the corner in one diagonal
  // step, so the ends lie (36 + sqrt 2) steps apart.
  LabelledCloud l;
  for (int i = 0; i < 20; ++i) l.push_back(at(i, 0, 0));
  for (int j = 1; j < 20; ++j) l.push_back(at(19, j, 0));
  const VoxelGraph graph(l, test::gridOf(l));
  const std::vector<double> d = graph.distancesFrom({0});
  CHECK(d[0] == 0.0);
  CHECK(d[19] == Approx(19 * 0.02));
  CHECK(d.back() == Approx((36 + std::sqrt(2.0)) * 0.02));
  // A voxel inside the corner: two diagonal steps past it, (34 + 2 sqrt 2).
  LabelledCloud bridged = l;
  bridged.push_back(at(18, 1, 0));
  const VoxelGraph bridged_graph(bridged, test::gridOf(bridged));
  const std::vector<double> b = bridged_graph.distancesFrom({0});
  CHECK(b[l.size() - 1] == Approx((34 + 2 * std::sqrt(2.0)) * 0.02));
  // No path leaves the voxels: a straight bar's far end is as far as along the bar.
  LabelledCloud gap = l;
  gap.erase(gap.begin() + 10);
  const VoxelGraph gap_graph(gap, test::gridOf(gap));
  CHECK(gap_graph.distancesFrom({0})[12] == VoxelGraph::kUnreached);
  // A limit leaves the far voxels unreached; a second source lowers only those nearer to it.
  const std::vector<double> near = graph.distancesFrom({0}, 0.1);
  CHECK(near[5] == Approx(0.1));
  CHECK(near[6] == VoxelGraph::kUnreached);
  std::vector<double> both = d;
  graph.lowerFrom({static_cast<int>(l.size()) - 1}, both);
  CHECK(both[0] == 0.0);
  CHECK(both.back() == 0.0);
  CHECK(both[19] == Approx(19 * 0.02));  // the corner: as far from either end
}

TEST_CASE("a voxel's depth counts the steps to the nearest surface voxel", "[detection]") {
  // A solid 7x7x7 cube: the shell has depth 0, the centre 3.
  LabelledCloud cube;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j)
      for (int k = 0; k < 7; ++k) cube.push_back(at(i, j, k));
  const VoxelGraph graph(cube, test::gridOf(cube));
  const std::vector<int> depth = graph.depths();
  CHECK(depth[0] == 0);
  CHECK(depth[(3 * 7 + 3) * 7 + 3] == 3);
  CHECK(depth[(1 * 7 + 3) * 7 + 3] == 1);
  CHECK(*std::max_element(depth.begin(), depth.end()) == 3);
}

TEST_CASE("geodesic distances and paths are a priority queue's, bit for bit", "[detection]") {
  // A random blob of 2 cm voxels (each cell of a 14 x 12 x 16 box kept with probability 0.6),
  // against a textbook Dijkstra over the same 26-neighbour steps with a priority queue of
  // (distance, voxel): the same distances exactly, and each voxel's parent the neighbour that
  // queue settles first among those that give its distance.
  std::mt19937 random(7);
  std::bernoulli_distribution keep(0.6);
  LabelledCloud blob;
  std::map<std::tuple<int, int, int>, int> cell_voxel;
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 14; ++i)
        if (keep(random)) {
          cell_voxel[{i, j, k}] = static_cast<int>(blob.size());
          blob.push_back(at(i, j, k));
        }
  const int n = static_cast<int>(blob.size());
  const VoxelGraph graph(blob, test::gridOf(blob));
  const int source = n / 2;
  std::vector<double> d(n, VoxelGraph::kUnreached);
  std::vector<int> parent(n, -2);
  graph.lowerFrom({source}, d, VoxelGraph::kUnreached, &parent);

  std::vector<double> ref(n, VoxelGraph::kUnreached);
  std::vector<int> ref_parent(n, -2);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  ref[source] = 0.0;
  ref_parent[source] = -1;
  open.emplace(0.0, source);
  while (!open.empty()) {
    const auto [dv, v] = open.top();
    open.pop();
    if (dv > ref[v]) continue;
    const int i = static_cast<int>(std::floor(blob[v].x / 0.02f));
    const int j = static_cast<int>(std::floor(blob[v].y / 0.02f));
    const int k = static_cast<int>(std::floor(blob[v].z / 0.02f));
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cell_voxel.find({i + dx, j + dy, k + dz});
          if (it == cell_voxel.end() || it->second == v) continue;
          const int w = it->second;
          const double dw =
              dv + graph.voxelSize() * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
          if (dw < ref[w]) {
            ref[w] = dw;
            ref_parent[w] = v;
            open.emplace(dw, w);
          }
        }
  }
  int reached = 0, same = 0, same_parent = 0;
  for (int v = 0; v < n; ++v) {
    reached += ref[v] < VoxelGraph::kUnreached;
    same += d[v] == ref[v];
    same_parent += parent[v] == ref_parent[v];
  }
  CHECK(reached > n / 2);
  CHECK(same == n);
  CHECK(same_parent == n);
}

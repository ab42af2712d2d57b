#include <catch2/catch.hpp>
#include <cmath>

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

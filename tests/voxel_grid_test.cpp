#include <catch2/catch.hpp>
#include <cmath>

#include "voxcap/core/error.h"
#include "voxcap/core/voxel_grid.h"
#include "voxcap/core/voxel_index.h"

using namespace voxcap;

namespace {

// The voxel centres of a column of the grid as the carver writes them: origin + (k + 0.5) * size,
// in float.
std::vector<float> columnCentres(const VoxelGrid& grid) {
  std::vector<float> z;
  for (int k = 0; k < grid.nz(); ++k) z.push_back(static_cast<float>(grid.centre(0, 0, k).z()));
  return z;
}

}  // namespace

TEST_CASE("cellOf puts every carved centre in its own cell; rounding p / size would not",
          "[voxel_grid]") {
  // The floor at z = 0 and 2 cm voxels: centres at 0.01, 0.03, 0.05, ... lie half way between the
  // multiples of the size, where rounding to the nearest multiple depends on float error.
  const VoxelGrid grid(Box3d{{-1.5, -1.5, 0.0}, {1.5, 1.5, 2.5}}, 0.02);
  const std::vector<float> z = columnCentres(grid);
  bool rounding_irregular = false;
  long long previous = 0;
  for (int k = 0; k < static_cast<int>(z.size()); ++k) {
    const Eigen::Vector3i c =
        grid.cellOf(Eigen::Vector3d(grid.centre(0, 0, 0).x(), grid.centre(0, 0, 0).y(), z[k]));
    CHECK(c.z() == k);
    const long long r = std::llround(static_cast<double>(z[k]) / 0.02);
    rounding_irregular |= k > 0 && r - previous != 1;  // two layers in one key, or a key skipped
    previous = r;
  }
  // Rounding to the nearest multiple, the rule this replaces, does not number the layers in order.
  CHECK(rounding_irregular);
}

TEST_CASE("cellOf is floor((p - origin) / size): cells, centres and outside points",
          "[voxel_grid]") {
  const VoxelGrid grid(Box3d{{-0.5, -0.25, 0.0}, {0.5, 0.25, 1.0}}, 0.05);
  CHECK(grid.origin() == Eigen::Vector3d(-0.5, -0.25, 0.0));
  CHECK(grid.nx() % VoxelGrid::kBlock == 0);
  for (int i : {0, 3, 19})
    for (int k : {0, 7, 19}) {
      const Eigen::Vector3i cell(i, 2, k);
      CHECK(grid.cellOf(grid.centre(cell)) == cell);
      // Anywhere inside the cell, up to just short of its faces.
      CHECK(grid.cellOf(grid.centre(cell) + Eigen::Vector3d::Constant(0.0249)) == cell);
      CHECK(grid.cellOf(grid.centre(cell) - Eigen::Vector3d::Constant(0.0249)) == cell);
    }
  CHECK(grid.cellOf(Eigen::Vector3d(-0.51, 0, 0)).x() == -1);
  CHECK_FALSE(grid.contains(grid.cellOf(Eigen::Vector3d(-0.51, 0, 0))));
  CHECK_FALSE(grid.contains(grid.cellOf(Eigen::Vector3d(std::nan(""), 0, 0))));
  CHECK_FALSE(grid.contains(grid.cellOf(Eigen::Vector3d(1e30, 0, 0))));
  CHECK_THROWS_AS(VoxelGrid(Box3d{{0, 0, 0}, {1, 1, 1}}, 0.0), Error);
}

TEST_CASE("VoxelGrid::around finds the lattice of voxels carved elsewhere", "[voxel_grid]") {
  const VoxelGrid carved(Box3d{{-1.5, -1.5, 0.0}, {1.5, 1.5, 2.5}}, 0.02);
  std::vector<Eigen::Vector3f> centres;
  for (const Eigen::Vector3i& c :
       {Eigen::Vector3i(70, 80, 40), Eigen::Vector3i(60, 85, 0), Eigen::Vector3i(75, 70, 90)})
    centres.push_back(carved.centre(c).cast<float>());
  const VoxelGrid found = VoxelGrid::around(centres, 0.02);
  // Same cells up to one shift, every centre in the middle of its cell.
  const Eigen::Vector3i shift = carved.cellOf(centres[0]) - found.cellOf(centres[0]);
  for (const auto& p : centres) {
    CHECK(carved.cellOf(p) - found.cellOf(p) == shift);
    CHECK((found.centre(found.cellOf(p)) - p.cast<double>()).norm() < 1e-6);
    CHECK(found.contains(found.cellOf(p)));
  }
}

TEST_CASE("VoxelIndex finds voxels and neighbours by cell and refuses two in one", "[voxel_grid]") {
  const VoxelGrid grid(Box3d{{0, 0, 0}, {1, 1, 1}}, 0.1);
  LabelledCloud cloud;
  for (const Eigen::Vector3i& c :
       {Eigen::Vector3i(2, 2, 2), Eigen::Vector3i(3, 2, 2), Eigen::Vector3i(5, 5, 5)}) {
    const Eigen::Vector3d p = grid.centre(c);
    cloud.push_back(VoxelPoint(static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z())));
  }
  const VoxelIndex index(cloud, grid);
  CHECK(index.voxelAt(index.slotOf(0) + index.faces()[0]) == 1);  // +x
  CHECK(index.voxelAt(index.slotOf(1) + index.faces()[1]) == 0);  // -x
  CHECK(index.voxelAt(index.slotOf(0) + index.faces()[2]) == -1);
  CHECK(index.voxelAt(Eigen::Vector3d(0.59, 0.51, 0.5)) == 2);    // any point of the cell
  CHECK(index.voxelAt(Eigen::Vector3d(0.45, 0.45, 0.45)) == -1);  // an empty cell inside the box
  CHECK(index.voxelAt(Eigen::Vector3d(5, 5, 5)) == -1);           // far outside
  cloud.push_back(cloud[1]);
  CHECK_THROWS_WITH(VoxelIndex(cloud, grid), Catch::Contains("voxels 1 and 3 share one cell"));
}

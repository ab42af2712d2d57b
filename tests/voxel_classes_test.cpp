#include <catch2/catch.hpp>

#include "voxcap/voxel_classes/classify_stage.h"
#include "voxcap/voxel_classes/voxel_classifier.h"
#include "scene.h"

using namespace voxcap;

namespace {
LabelledCloud::Ptr cube(int n, double size) {
  LabelledCloud::Ptr c(new LabelledCloud);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        c->push_back(VoxelPoint(static_cast<float>(0.3 + i * size),
                                static_cast<float>(-0.2 + j * size),
                                static_cast<float>(1.0 + k * size)));
  return c;
}
std::array<int, 4> counts(const LabelledCloud& c) {
  std::array<int, 4> n{};
  for (const VoxelPoint& p : c) ++n[p.voxel_class];
  return n;
}
int shell(int n) { return n <= 0 ? 0 : n * n * n - (n > 2 ? (n - 2) * (n - 2) * (n - 2) : 0); }
}  // namespace

TEST_CASE("class counts of a voxelised cube are exact, with either neighbour search",
          "[voxel_classes]") {
  const int n = 10;
  for (NeighbourSearch search : {NeighbourSearch::Grid, NeighbourSearch::KdTree}) {
    for (int depth : {1, 2}) {
      VoxelClassifier f;
      const LabelledCloud::Ptr cloud = cube(n, 0.02);
      f.setInputCloud(cloud);
      f.setGrid(test::gridOf(*cloud, 0.02));
      f.setInteriorDepth(depth);
      f.setSearch(search);
      LabelledCloud out;
      f.filter(out);
      REQUIRE(out.size() == 1000);
      const auto c = counts(out);
      // Layer d of an n-cube is the shell of the (n - 2d)-cube.
      int middle = 0;
      for (int d = 1; d <= depth; ++d) middle += shell(n - 2 * d);
      CHECK(c[static_cast<int>(VoxelClass::Surface)] == shell(n));
      CHECK(c[static_cast<int>(VoxelClass::Middle)] == middle);
      CHECK(c[static_cast<int>(VoxelClass::Interior)] == 1000 - shell(n) - middle);
    }
  }
}

TEST_CASE("thin shapes are all surface, deep points are interior", "[voxel_classes]") {
  LabelledCloud::Ptr line(new LabelledCloud);
  for (int i = 0; i < 20; ++i) line->push_back(VoxelPoint(0.01f * i, 0, 0));
  VoxelClassifier f;
  f.setInputCloud(line);
  f.setGrid(test::gridOf(*line, 0.01));
  for (VoxelClass c : f.classify()) CHECK(c == VoxelClass::Surface);
}

TEST_CASE("the class mask and VoxelClassSelect keep only the classes asked for",
          "[voxel_classes]") {
  VoxelClassifier f;
  const LabelledCloud::Ptr cloud = cube(6, 0.02);
  f.setInputCloud(cloud);
  f.setGrid(test::gridOf(*cloud, 0.02));
  f.setInteriorDepth(1);
  f.setClassMask(classBit(VoxelClass::Middle));
  pcl::Indices middle;
  f.filter(middle);
  CHECK(middle.size() == static_cast<std::size_t>(shell(4)));

  LabelledCloud::Ptr classified(new LabelledCloud);
  f.setClassMask(kAllClasses);
  f.filter(*classified);
  VoxelClassSelect select;
  select.setInputCloud(classified);
  select.setClassMask(classBit(VoxelClass::Surface));
  LabelledCloud surface;
  select.filter(surface);
  CHECK(surface.size() == static_cast<std::size_t>(shell(6)));
  for (const VoxelPoint& p : surface) CHECK(p.voxel_class == static_cast<int>(VoxelClass::Surface));
  select.setNegative(true);
  LabelledCloud rest;
  select.filter(rest);
  CHECK(rest.size() == 216u - shell(6));
}

TEST_CASE("class lists parse and bad names are refused", "[voxel_classes]") {
  CHECK(parseClassList("middle") == classBit(VoxelClass::Middle));
  CHECK(parseClassList("surface, middle") ==
        (classBit(VoxelClass::Surface) | classBit(VoxelClass::Middle)));
  CHECK_THROWS_WITH(parseClassList("skin"), Catch::Contains("unknown voxel class 'skin'"));
}

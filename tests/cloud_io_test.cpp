#include <catch2/catch.hpp>
#include <fstream>

#include "scene.h"
#include "voxcap/io/cloud_io.h"

using namespace voxcap;

TEST_CASE("a labelled cloud written as binary PCD reloads with labels and classes", "[cloud_io]") {
  test::TempDir dir;
  LabelledCloud cloud;
  for (int i = 0; i < 50; ++i) {
    VoxelPoint p(0.02f * i, -0.01f * i, 1.0f, static_cast<std::uint32_t>(i % 11));
    p.voxel_class = static_cast<std::uint8_t>(i % 4);
    cloud.push_back(p);
  }
  savePcd(dir.file("c.pcd"), cloud);
  std::ifstream in(dir.file("c.pcd"));
  std::string header((std::istreambuf_iterator<char>(in)), {});
  CHECK_THAT(header, Catch::Contains("FIELDS x y z label voxel_class"));
  CHECK_THAT(header, Catch::Contains("DATA binary"));
  const LabelledCloud back = loadPcd(dir.file("c.pcd"));
  REQUIRE(back.size() == 50);
  for (int i = 0; i < 50; ++i) {
    CHECK(back[i].x == Approx(0.02f * i));
    CHECK(back[i].label == static_cast<std::uint32_t>(i % 11));
    CHECK(back[i].voxel_class == i % 4);
  }
}

TEST_CASE("an empty cloud can be dumped and reloaded", "[cloud_io]") {
  test::TempDir dir;
  savePcd(dir.file("e.pcd"), LabelledCloud());
  CHECK(loadPcd(dir.file("e.pcd")).empty());
  CHECK_THROWS(loadPcd(dir.file("missing.pcd")));
}

#include <catch2/catch.hpp>

#include "voxcap/core/error.h"
#include "voxcap/pipeline/options.h"

using namespace voxcap;

TEST_CASE("options take defaults and parse text values by type", "[options]") {
  double size;
  int views;
  bool fast;
  std::string mode;
  Options o("carve.sfs");
  o.add("voxel_size", "edge in metres", &size, 0.02);
  o.add("min_views", "cameras that must agree", &views, 0);
  o.add("fast", "use the table", &fast, true);
  o.add("mode", "how", &mode, std::string("lut"));
  CHECK(size == 0.02);
  CHECK(views == 0);
  o.set("voxel_size", "0.01");
  o.set("min_views", "3");
  o.set("fast", "false");
  o.set("mode", "naive");
  CHECK(size == 0.01);
  CHECK(views == 3);
  CHECK_FALSE(fast);
  CHECK(mode == "naive");
  CHECK(o.list()[0].value == "0.01");
  CHECK(o.list()[0].default_value == "0.02");
}

TEST_CASE("an unknown option names the valid ones; a bad value names the type", "[options]") {
  double size;
  int views;
  bool fast;
  Options o("carve.sfs");
  o.add("voxel_size", "", &size, 0.02);
  o.add("min_views", "", &views, 0);
  o.add("fast", "", &fast, true);
  CHECK_THROWS_WITH(o.set("voxelsize", "1"),
                    Catch::Contains("stage 'carve.sfs': unknown option 'voxelsize'; valid options: "
                                    "voxel_size, min_views, fast"));
  CHECK_THROWS_WITH(o.set("voxel_size", "big"),
                    Catch::Contains("option 'voxel_size' must be a number, got 'big'"));
  CHECK_THROWS_WITH(o.set("min_views", "2.5"), Catch::Contains("must be an integer"));
  CHECK_THROWS_WITH(o.set("fast", "maybe"), Catch::Contains("must be true or false"));
  CHECK(size == 0.02);
}

#include <catch2/catch.hpp>

#include "scene.h"
#include "voxcap/core/error.h"
#include "voxcap/io/joints_csv.h"

using namespace voxcap;

namespace {
std::string errorOf(const std::string& text) {
  try {
    parseJointsCsv(text, "joints.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("joints.csv round trip keeps values and empty cells", "[joints_csv]") {
  test::TempDir dir;
  Skeleton a, b;
  for (int j = 0; j < kNumJoints; ++j)
    a.set(static_cast<Joint>(j), {0.1 * j, -0.2 * j, 1.0 + 0.01 * j});
  b.set(Joint::Head, {0.5, 0.25, 1.7});
  {
    JointsCsvWriter w(dir.file("joints.csv"));
    w.write(0, a);
    w.write(1, b);
    w.write(2, Skeleton());
  }
  const auto rows = readJointsCsv(dir.file("joints.csv"));
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].pose.complete());
  CHECK((rows[0].pose[Joint::RAnkle] - a[Joint::RAnkle]).norm() < 1e-6);
  CHECK(rows[1].pose.has(Joint::Head));
  CHECK_FALSE(rows[1].pose.has(Joint::Neck));
  CHECK(rows[2].pose.empty());
  CHECK(rows[2].frame == 2);
}

TEST_CASE("columns may come in any order", "[joints_csv]") {
  const auto rows = parseJointsCsv("head_z,frame,head_x,head_y\n1.7,4,0.1,0.2\n", "x.csv");
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].frame == 4);
  CHECK(rows[0].pose[Joint::Head].x() == 0.1);
  CHECK(rows[0].pose[Joint::Head].z() == 1.7);
  CHECK_FALSE(rows[0].pose.has(Joint::Neck));
}

TEST_CASE("malformed joints.csv names the line, column and problem", "[joints_csv]") {
  CHECK_THAT(errorOf(""), Catch::Contains("empty file"));
  CHECK_THAT(errorOf("head_x,head_y,head_z\n1,2,3\n"), Catch::Contains("no 'frame' column"));
  CHECK_THAT(errorOf("frame,toe_x,toe_y,toe_z\n"), Catch::Contains("unknown column 'toe_x'"));
  CHECK_THAT(errorOf("frame,head_x,head_y\n"), Catch::Contains("needs all of _x, _y, _z"));
  CHECK_THAT(errorOf("frame,head_x,head_y,head_z\n0,1,2,3\n1,1,abc,3\n"),
             Catch::Contains("joints.csv:3") && Catch::Contains("'head_y'") &&
                 Catch::Contains("'abc' is not a finite number"));
  CHECK_THAT(errorOf("frame,head_x,head_y,head_z\n0,1,2\n"), Catch::Contains("has 3 cells"));
  CHECK_THAT(errorOf("frame,head_x,head_y,head_z\n0,1,,3\n"),
             Catch::Contains("some coordinates empty"));
  CHECK_THAT(errorOf("frame,head_x,head_y,head_z\n3,1,2,3\n2,1,2,3\n"),
             Catch::Contains("frames must increase"));
  CHECK_THAT(errorOf("frame,head_x,head_y,head_z\n0,nan,2,3\n"),
             Catch::Contains("not a finite number"));
}

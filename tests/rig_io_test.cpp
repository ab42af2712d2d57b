#include <catch2/catch.hpp>
#include <fstream>
#include <regex>

#include "scene.h"
#include "voxcap/core/error.h"
#include "voxcap/io/rig_io.h"

using namespace voxcap;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void spit(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// The rig written by writeRig with one piece of its text replaced.
std::string brokenRig(const test::TempDir& dir, const std::string& from, const std::string& to) {
  Rig rig = test::ringRig(2);
  writeRig(dir.file("good.yaml"), rig);
  std::string text = slurp(dir.file("good.yaml"));
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  spit(dir.file("bad.yaml"), text);
  return dir.file("bad.yaml");
}

std::string errorOf(const std::string& path) {
  try {
    readRig(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a rig survives a write and read unchanged", "[rig_io]") {
  test::TempDir dir;
  Rig rig = test::ringRig(4, 4.0, 2.0, 656, 490, true);
  rig.frame_count = 12;
  rig.volume = Box3d{{-1, -1, 0}, {1, 1, 2.2}};
  rig.subject_height = 1.75;
  writeRig(dir.file("rig.yaml"), rig);
  const Rig back = readRig(dir.file("rig.yaml"));
  REQUIRE(back.cameras.size() == 4);
  CHECK(back.frame_count == 12);
  CHECK(back.fps == 60);
  REQUIRE(back.volume);
  CHECK(back.volume->max.z() == Approx(2.2));
  CHECK(*back.subject_height == Approx(1.75));
  for (size_t i = 0; i < 4; ++i) {
    const Camera &a = rig.cameras[i], &b = back.cameras[i];
    CHECK(a.name == b.name);
    CHECK(b.width == 656);
    CHECK((a.K - b.K).norm() < 1e-12);
    CHECK((a.cam_from_world.rotation - b.cam_from_world.rotation).norm() < 1e-12);
    CHECK((a.cam_from_world.translation - b.cam_from_world.translation).norm() < 1e-12);
    for (int k = 0; k < 5; ++k) CHECK(a.dist[k] == b.dist[k]);
  }
}

TEST_CASE("the spec's example rig.yaml is read", "[rig_io]") {
  test::TempDir dir;
  spit(dir.file("rig.yaml"), R"(%YAML:1.0
---
format: "voxcap-dataset-1"
fps: 60.
frame_count: 600
cameras:
   - name: "C1"
     width: 656
     height: 490
     K: !!opencv-matrix
        rows: 3
        cols: 3
        dt: d
        data: [ 800., 0., 328., 0., 800., 245., 0., 0., 1. ]
     dist: !!opencv-matrix
        rows: 1
        cols: 5
        dt: d
        data: [ 0., 0., 0., 0., 0. ]
     R: !!opencv-matrix
        rows: 3
        cols: 3
        dt: d
        data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
     t: !!opencv-matrix
        rows: 3
        cols: 1
        dt: d
        data: [ 0., 0., 4. ]
)");
  const Rig rig = readRig(dir.file("rig.yaml"));
  REQUIRE(rig.cameras.size() == 1);
  CHECK(rig.frame_count == 600);
  CHECK(rig.cameras[0].K(0, 2) == 328.0);
  CHECK(rig.cameras[0].cam_from_world.translation.z() == 4.0);
  const auto px = rig.cameras[0].project({0, 0, 0});
  REQUIRE(px);
  CHECK(px->x() == Approx(328));
}

TEST_CASE("bad rig files are rejected with the file, camera and problem named", "[rig_io]") {
  test::TempDir dir;
  SECTION("missing file") {
    CHECK_THAT(errorOf(dir.file("nope.yaml")), Catch::Contains("nope.yaml: file not found"));
  }
  SECTION("not YAML") {
    spit(dir.file("bad.yaml"), "%YAML:1.0\n---\ncameras: [ {name: \n");
    CHECK_THAT(errorOf(dir.file("bad.yaml")), Catch::Contains("bad.yaml"));
  }
  SECTION("missing key") {
    const std::string path = brokenRig(dir, "height:", "heigth:");
    const std::string e = errorOf(path);
    CHECK_THAT(e, Catch::Contains("bad.yaml") && Catch::Contains("cameras[0] (C1)") &&
                      Catch::Contains("missing key 'height'"));
  }
  SECTION("wrong matrix shape") {
    const std::string path =
        brokenRig(dir, "rows: 3\n         cols: 1", "rows: 1\n         cols: 3");
    // t given as 1x3 is accepted (a vector either way); K as 3x1 is not.
    CHECK(errorOf(path).empty());
    const std::string path2 =
        brokenRig(dir, "rows: 3\n         cols: 3", "rows: 1\n         cols: 9");
    CHECK_THAT(errorOf(path2), Catch::Contains("'K' must be 3x3, got 1x9"));
  }
  SECTION("NaN") {
    Rig rig = test::ringRig(1);
    writeRig(dir.file("good.yaml"), rig);
    std::string text = slurp(dir.file("good.yaml"));
    text =
        std::regex_replace(text, std::regex("dist: !!opencv-matrix\n(.*\n){3}.*data: \\[ [^,]+,"),
                           "dist: !!opencv-matrix\n         rows: 1\n         cols: 5\n         "
                           "dt: d\n         data: [ .Nan,");
    spit(dir.file("bad.yaml"), text);
    CHECK_THAT(errorOf(dir.file("bad.yaml")), Catch::Contains("'dist' contains NaN"));
  }
  SECTION("R not a rotation") {
    Rig rig = test::ringRig(1);
    rig.cameras[0].cam_from_world.rotation(0, 0) *= 1.1;
    writeRig(dir.file("bad.yaml"), rig);
    CHECK_THAT(errorOf(dir.file("bad.yaml")), Catch::Contains("R is not orthonormal"));
    rig = test::ringRig(1);
    rig.cameras[0].cam_from_world.rotation.row(0) *= -1;
    writeRig(dir.file("bad2.yaml"), rig);
    CHECK_THAT(errorOf(dir.file("bad2.yaml")), Catch::Contains("reflection"));
  }
  SECTION("camera behind the volume") {
    Rig rig = test::ringRig(2);
    rig.volume = Box3d{Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 2)};
    // Turned half a turn about its own y axis: it now looks away from the volume.
    const Eigen::Matrix3d flip = Eigen::Vector3d(-1, 1, -1).asDiagonal();
    rig.cameras[1].cam_from_world.rotation = flip * rig.cameras[1].cam_from_world.rotation;
    rig.cameras[1].cam_from_world.translation = flip * rig.cameras[1].cam_from_world.translation;
    writeRig(dir.file("bad.yaml"), rig);
    CHECK_THAT(errorOf(dir.file("bad.yaml")),
               Catch::Contains("camera 'C2': the capture volume is behind it"));
  }
  SECTION("wrong format tag") {
    const std::string path = brokenRig(dir, "voxcap-dataset-1", "voxcap-dataset-9");
    CHECK_THAT(errorOf(path), Catch::Contains("format must be"));
  }
  SECTION("duplicate camera names") {
    Rig rig = test::ringRig(2);
    rig.cameras[1].name = "C1";
    writeRig(dir.file("bad.yaml"), rig);
    CHECK_THAT(errorOf(dir.file("bad.yaml")), Catch::Contains("'C1' appears twice"));
  }
}

// Calibration formats of other tools: what they read, what they write back, and what they refuse.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <random>
#include <sstream>

#include "scene.h"
#include "voxcap/core/error.h"
#include "voxcap/rig_formats/pose2sim_calib.h"
#include "voxcap/rig_formats/rig_formats.h"
#include "voxcap/rig_formats/toml_subset.h"

using namespace voxcap;

namespace {

// Points spread over a person-sized box at `centre`.
std::vector<Eigen::Vector3d> samplePoints(const Eigen::Vector3d& centre, int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i)
    pts.push_back(centre + Eigen::Vector3d(0.8 * u(rng), 0.8 * u(rng), 1.0 + 0.9 * u(rng)));
  return pts;
}

// The largest pixel difference between two rigs' projections of `pts`, camera by camera.
double largestProjectionGap(const Rig& a, const Rig& b, const std::vector<Eigen::Vector3d>& pts) {
  REQUIRE(a.cameras.size() == b.cameras.size());
  double worst = 0;
  for (size_t c = 0; c < a.cameras.size(); ++c) {
    CHECK(a.cameras[c].name == b.cameras[c].name);
    CHECK(a.cameras[c].width == b.cameras[c].width);
    CHECK(a.cameras[c].height == b.cameras[c].height);
    for (const Eigen::Vector3d& x : pts) {
      const auto pa = a.cameras[c].project(x), pb = b.cameras[c].project(x);
      REQUIRE(pa.has_value() == pb.has_value());
      if (pa) worst = std::max(worst, (*pa - *pb).norm());
    }
  }
  return worst;
}

Rig distortedRig() {
  Rig rig = test::ringRig(4, 4.0, 2.0, 656, 490, /*distort=*/true);
  rig.cameras[1].dist = {-0.21, 0.07, 0.0012, -0.0008, 0.0};
  rig.cameras[3].dist = {-0.18, 0.05, -0.0005, 0.0009, -0.011};  // with k3
  rig.cameras[2].K(0, 1) = 0.0;
  rig.cameras[2].K(1, 1) *= 1.003;
  return rig;
}

}  // namespace

TEST_CASE("the TOML subset reads tables, nested arrays over lines, strings and comments",
          "[rig_formats]") {
  const std::string text =
      "# a comment\n"
      "top = 3\n"
      "[cam_a]\n"
      "name = \"say \\\"hi\\\"\"  # trailing comment\n"
      "m = [ [1, 2.5],\n"
      "      [ -3e-2, 1_000 ], ]\n"
      "flag = false\n";
  const std::vector<TomlTable> tables = parseToml(text, "t.toml");
  REQUIRE(tables.size() == 2);
  CHECK(tables[0].find("top")->number == 3);
  REQUIRE(tables[1].name == "cam_a");
  CHECK(tables[1].find("name")->text == "say \"hi\"");
  const TomlValue& m = *tables[1].find("m");
  REQUIRE(m.items.size() == 2);
  CHECK(m.items[0].items[1].number == 2.5);
  CHECK(m.items[1].items[0].number == -0.03);
  CHECK(m.items[1].items[1].number == 1000);
  CHECK(m.items[1].line == 6);
  CHECK(tables[1].find("flag")->kind == TomlValue::Kind::kBool);
  CHECK_FALSE(tables[1].find("flag")->boolean);

  CHECK_THROWS_WITH(parseToml("[a]\nx = 1\nx = 2\n", "t.toml"),
                    Catch::Contains("t.toml:3") && Catch::Contains("'x' appears twice"));
  CHECK_THROWS_WITH(parseToml("[a]\nx = [1, 2\n", "t.toml"), Catch::Contains("unterminated array"));
  CHECK_THROWS_WITH(parseToml("x = {a = 1}\n", "t.toml"), Catch::Contains("inline tables"));
  CHECK_THROWS_WITH(parseToml("x = 1 2\n", "t.toml"), Catch::Contains("t.toml:1"));
  // Numbers written by tomlNumber read back to the same double.
  for (double v : {0.1, -1.0 / 3.0, 1e-300, 6.02214076e23, 5.0}) {
    const std::vector<TomlTable> t = parseToml("v = " + tomlNumber(v) + "\n", "n.toml");
    CHECK(t[0].find("v")->number == v);
  }
}

TEST_CASE("a Pose2Sim Calib.toml written from a rig projects as the rig does", "[rig_formats]") {
  const Rig rig = distortedRig();
  const Rig back = parsePose2SimCalib(formatPose2SimCalib(rig), "round.toml");
  CHECK(largestProjectionGap(rig, back, samplePoints({0, 0, 0}, 500)) <= 1e-6);
  CHECK(back.cameras[3].dist[4] == rig.cameras[3].dist[4]);
  // Four terms, as Pose2Sim writes, when there is no k3; five (Anipose's layout) when there is.
  const std::string text = formatPose2SimCalib(rig);
  CHECK(text.find("[" + rig.cameras[0].name + "]") != std::string::npos);
  const std::vector<TomlTable> tables = parseToml(text, "round.toml");
  CHECK(tables[1].find("distortions")->items.size() == 4);
  CHECK(tables[4].find("distortions")->items.size() == 5);
  CHECK(tables[1].find("fisheye")->boolean == false);
}

TEST_CASE("the Pose2Sim demo's Calib_qualisys.toml projects as cv::projectPoints with its numbers",
          "[rig_formats]") {
  const std::string dir = test::sharedDir();
  if (dir.empty()) {
    WARN("skipped: ../shared/data is absent (the Pose2Sim demo's calibration)");
    return;
  }
  const std::string path = dir + "/data/real/pose2sim_balancing/calibration/Calib_qualisys.toml";
  const Rig rig = importRig("pose2sim", path);
  REQUIRE(rig.cameras.size() == 4);
  CHECK(rig.cameras[0].name == "cam_01");
  CHECK(rig.cameras[0].width == 1088);
  CHECK(rig.cameras[0].height == 1920);
  // Two of the file's cameras, typed from it as cv2.projectPoints would be given them.
  struct Numbers {
    int index;
    double K[9], dist[4], rvec[3], tvec[3];
  };
  const Numbers cams[] = {
      {0,
       {1681.244873046875, 0, 532.97369384375, 0, 1681.075439453125, 948.137390140625, 0, 0, 1},
       {-0.000721609375, 0.002187234375, 9.5e-06, 1.078125e-05},
       {1.6882754799999993, 1.0483220499999997, -0.41955852000000016},
       {0.3211048899999996, 0.9563320600000009, 2.8907130499999996}},
      {2,
       {1681.598388671875, 0, 513.20837403125, 0, 1681.509887703125, 955.005126953125, 0, 0, 1},
       {-0.000729765625, 0.00215034375, -8.46875e-06, -8.078125e-06},
       {0.8109654899999995, -2.1972129299999996, 1.3760277799999996},
       {-0.7934803899999995, 0.32283594000000126, 4.353514870000001}}};
  // The subject stands near x = -1.4, y = 0 (the data's README).
  const std::vector<Eigen::Vector3d> pts = samplePoints({-1.4, 0.0, 0.0}, 300);
  std::vector<cv::Point3d> cv_pts;
  for (const auto& p : pts) cv_pts.emplace_back(p.x(), p.y(), p.z());
  for (const Numbers& n : cams) {
    std::vector<cv::Point2d> expected;
    cv::projectPoints(cv_pts, cv::Mat(3, 1, CV_64F, const_cast<double*>(n.rvec)),
                      cv::Mat(3, 1, CV_64F, const_cast<double*>(n.tvec)),
                      cv::Mat(3, 3, CV_64F, const_cast<double*>(n.K)),
                      cv::Mat(1, 4, CV_64F, const_cast<double*>(n.dist)), expected);
    double worst = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      const auto p = rig.cameras[n.index].project(pts[i]);
      REQUIRE(p);
      worst = std::max(worst, (*p - Eigen::Vector2d(expected[i].x, expected[i].y)).norm());
    }
    CHECK(worst <= 1e-6);
  }
  // Exported and read again: the same projections.
  test::TempDir tmp;
  exportRig("pose2sim", rig, tmp.file("Calib.toml"));
  CHECK(largestProjectionGap(rig, importRig("pose2sim", tmp.file("Calib.toml")), pts) <= 1e-6);
}

TEST_CASE("a bad Calib.toml is refused with the file, the line and the key named",
          "[rig_formats]") {
  const std::string good =
      "[cam_1]\n"
      "name = \"cam_1\"\n"
      "size = [ 640.0, 480.0]\n"
      "matrix = [ [ 500.0, 0.0, 320.0], [ 0.0, 500.0, 240.0], [ 0.0, 0.0, 1.0]]\n"
      "distortions = [ 0.0, 0.0, 0.0, 0.0]\n"
      "rotation = [ 0.0, 0.0, 0.0]\n"
      "translation = [ 0.0, 0.0, 3.0]\n"
      "fisheye = false\n";
  CHECK(parsePose2SimCalib(good, "c.toml").cameras.size() == 1);
  auto without = [&](const std::string& key) {
    std::string s;
    std::istringstream in(good);
    for (std::string line; std::getline(in, line);)
      if (line.rfind(key + " =", 0) != 0) s += line + "\n";
    return s;
  };
  auto replaced = [&](const std::string& key, const std::string& value) {
    return without(key) + key + " = " + value + "\n";
  };
  CHECK_THROWS_WITH(parsePose2SimCalib(without("matrix"), "c.toml"),
                    Catch::Contains("c.toml:1") && Catch::Contains("[cam_1]") &&
                        Catch::Contains("missing key 'matrix'"));
  CHECK_THROWS_WITH(parsePose2SimCalib(without("translation"), "c.toml"),
                    Catch::Contains("missing key 'translation'"));
  CHECK_THROWS_WITH(parsePose2SimCalib(replaced("distortions", "[0.1, 0.2]"), "c.toml"),
                    Catch::Contains("'distortions' has 2 values, expected 4 or 5"));
  CHECK_THROWS_WITH(parsePose2SimCalib(replaced("fisheye", "true"), "c.toml"),
                    Catch::Contains("fisheye cameras"));
  CHECK_THROWS_WITH(parsePose2SimCalib(replaced("size", "[640.5, 480]"), "c.toml"),
                    Catch::Contains("'size' must be two positive whole numbers"));
  CHECK_THROWS_WITH(
      parsePose2SimCalib(replaced("matrix", "[[-5, 0, 1], [0, 5, 1], [0, 0, 1]]"), "c.toml"),
      Catch::Contains("positive focal lengths"));
  CHECK_THROWS_WITH(parsePose2SimCalib(replaced("rotation", "[0, \"x\", 0]"), "c.toml"),
                    Catch::Contains("'rotation'[1] must be a number"));
  CHECK_THROWS_WITH(parsePose2SimCalib("[metadata]\nerror = 0.0\n", "c.toml"),
                    Catch::Contains("no camera tables"));
  CHECK_THROWS_WITH(parsePose2SimCalib("%YAML:1.0\nfps: 3\n", "rig.yaml"),
                    Catch::Contains("rig.yaml:1") && Catch::Contains("not TOML"));
  CHECK_THROWS_WITH(importRig("pose2sim", "/no/such/Calib.toml"),
                    Catch::Contains("/no/such/Calib.toml") && Catch::Contains("not found"));
  CHECK_THROWS_WITH(importRig("colmap", "x"),
                    Catch::Contains("unknown calibration format 'colmap'") &&
                        Catch::Contains("valid: pose2sim, easymocap, opencv"));
}

TEST_CASE(
    "EasyMocap's intri.yml and extri.yml: written and read back, and read as EasyMocap "
    "writes them",
    "[rig_formats]") {
  test::TempDir tmp;
  const Rig rig = distortedRig();
  exportRig("easymocap", rig, tmp.file("easymocap"));
  CHECK(std::filesystem::exists(tmp.file("easymocap/intri.yml")));
  const Rig back = importRig("easymocap", tmp.file("easymocap"));
  REQUIRE(back.cameras.size() == rig.cameras.size());
  double worst = 0;
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    CHECK(back.cameras[c].name == rig.cameras[c].name);
    // No size in the format: the principal point's doubled.
    CHECK(back.cameras[c].width == std::lround(2 * rig.cameras[c].K(0, 2) + 1));
    for (const Eigen::Vector3d& x : samplePoints({0, 0, 0}, 200))
      worst = std::max(worst, (*rig.cameras[c].project(x) - *back.cameras[c].project(x)).norm());
  }
  CHECK(worst <= 1e-6);

  // The layout EasyMocap's FileStorage writes (camera names that look like numbers, 1x5 dist,
  // R_ the Rodrigues vector beside Rot_), checked against cv::projectPoints with its numbers.
  std::filesystem::create_directories(tmp.file("em"));
  std::ofstream(tmp.file("em/intri.yml")) << "%YAML:1.0\n---\nnames:\n  - \"01\"\n"
                                             "K_01: !!opencv-matrix\n  rows: 3\n  cols: 3\n"
                                             "  dt: d\n  data: [ 1000., 0., 639.5, 0., 1001., "
                                             "359.5, 0., 0., 1. ]\n"
                                             "dist_01: !!opencv-matrix\n  rows: 1\n  cols: 5\n"
                                             "  dt: d\n  data: [ -0.1, 0.02, 0.001, -0.002, 0. ]\n";
  std::ofstream(tmp.file("em/extri.yml"))
      << "%YAML:1.0\n---\nnames:\n  - \"01\"\n"
         "R_01: !!opencv-matrix\n  rows: 3\n  cols: 1\n  dt: d\n  data: [ 1.9, 0.1, -0.2 ]\n"
         "T_01: !!opencv-matrix\n  rows: 3\n  cols: 1\n  dt: d\n  data: [ 0.1, 1.2, 3.5 ]\n";
  const Rig em = importRig("easymocap", tmp.file("em"));
  REQUIRE(em.cameras.size() == 1);
  CHECK(em.cameras[0].name == "01");
  CHECK(em.cameras[0].width == 1280);
  CHECK(em.cameras[0].height == 720);
  double K[9] = {1000, 0, 639.5, 0, 1001, 359.5, 0, 0, 1}, dist[5] = {-0.1, 0.02, 0.001, -0.002, 0},
         rvec[3] = {1.9, 0.1, -0.2}, tvec[3] = {0.1, 1.2, 3.5};
  std::vector<cv::Point3d> pts;
  for (const Eigen::Vector3d& x : samplePoints({0, 0, 0}, 50))
    pts.emplace_back(x.x(), x.y(), x.z());
  std::vector<cv::Point2d> expected;
  cv::projectPoints(pts, cv::Mat(3, 1, CV_64F, rvec), cv::Mat(3, 1, CV_64F, tvec),
                    cv::Mat(3, 3, CV_64F, K), cv::Mat(1, 5, CV_64F, dist), expected);
  double gap = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto p = em.cameras[0].project({pts[i].x, pts[i].y, pts[i].z});
    if (p) gap = std::max(gap, (*p - Eigen::Vector2d(expected[i].x, expected[i].y)).norm());
  }
  CHECK(gap <= 1e-6);

  std::ofstream(tmp.file("em/extri.yml")) << "%YAML:1.0\n---\nnames:\n  - \"02\"\n";
  CHECK_THROWS_WITH(importRig("easymocap", tmp.file("em")),
                    Catch::Contains("extri.yml") && Catch::Contains("camera '01'"));
  std::ofstream(tmp.file("em/extri.yml")) << "%YAML:1.0\n---\nnames:\n  - \"01\"\n";
  CHECK_THROWS_WITH(importRig("easymocap", tmp.file("em")),
                    Catch::Contains("extri.yml") && Catch::Contains("missing key 'R_01'"));
  CHECK_THROWS_WITH(importRig("easymocap", tmp.file("none")),
                    Catch::Contains("intri.yml") && Catch::Contains("not found"));
}

TEST_CASE(
    "OpenCV FileStorage per camera: written and read back, the calibration sample's keys "
    "read, bad files named",
    "[rig_formats]") {
  test::TempDir tmp;
  const Rig rig = distortedRig();
  exportRig("opencv", rig, tmp.file("cv"));
  const Rig back = importRig("opencv", tmp.file("cv"));
  CHECK(largestProjectionGap(rig, back, samplePoints({0, 0, 0}, 300)) <= 1e-6);

  // What OpenCV's calibration sample writes for a camera, plus the board's rvec and tvec as the
  // world: read without a conversion.
  std::filesystem::create_directories(tmp.file("sample"));
  std::ofstream(tmp.file("sample/left.yml"))
      << "%YAML:1.0\n---\ncalibration_time: \"x\"\nimage_width: 640\nimage_height: 480\n"
         "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
         "   data: [ 520., 0., 320.5, 0., 521., 240.5, 0., 0., 1. ]\n"
         "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
         "   data: [ 0.05, -0.1, 0., 0., 0.01 ]\n"
         "rvec: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ 0.3, -0.2, 0.1 ]\n"
         "tvec: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ 0., 0.1, 2.5 ]\n";
  const Rig sample = importRig("opencv", tmp.file("sample"));
  REQUIRE(sample.cameras.size() == 1);
  CHECK(sample.cameras[0].name == "left");
  CHECK(sample.cameras[0].width == 640);
  CHECK(sample.cameras[0].dist[4] == 0.01);
  double K[9] = {520, 0, 320.5, 0, 521, 240.5, 0, 0, 1}, dist[5] = {0.05, -0.1, 0, 0, 0.01},
         rvec[3] = {0.3, -0.2, 0.1}, tvec[3] = {0, 0.1, 2.5};
  std::vector<cv::Point3d> pts = {{0.1, 0.2, 0.3}, {-0.4, 0.1, 0.0}, {0.3, -0.3, 0.5}};
  std::vector<cv::Point2d> expected;
  cv::projectPoints(pts, cv::Mat(3, 1, CV_64F, rvec), cv::Mat(3, 1, CV_64F, tvec),
                    cv::Mat(3, 3, CV_64F, K), cv::Mat(1, 5, CV_64F, dist), expected);
  for (size_t i = 0; i < pts.size(); ++i)
    CHECK((*sample.cameras[0].project({pts[i].x, pts[i].y, pts[i].z}) -
           Eigen::Vector2d(expected[i].x, expected[i].y))
              .norm() <= 1e-6);

  std::ofstream(tmp.file("sample/right.yml"))
      << "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
         "   data: [ 520., 0., 320.5, 0., 521., 240.5, 0., 0., 1. ]\n";
  CHECK_THROWS_WITH(importRig("opencv", tmp.file("sample")),
                    Catch::Contains("right.yml") && Catch::Contains("missing the distortion") &&
                        Catch::Contains("distortion_coefficients"));
  std::ofstream(tmp.file("sample/right.yml")) << "camera_matrix: [1, 2\n";
  CHECK_THROWS_WITH(importRig("opencv", tmp.file("sample")),
                    Catch::Contains("right.yml") && Catch::Contains("not valid YAML"));
  std::filesystem::remove(tmp.file("sample/right.yml"));
  std::ofstream(tmp.file("sample/right.xml")) << "<opencv_storage></opencv_storage>\n";
  CHECK_THROWS_WITH(importRig("opencv", tmp.file("sample")), Catch::Contains("XML is not read"));
}

TEST_CASE("HumanEva .cal files: written and read back through the toolkit's reader",
          "[rig_formats]") {
  test::TempDir tmp;
  const Rig rig = distortedRig();
  exportRig("humaneva", rig, tmp.file("cal"));
  CHECK(std::filesystem::exists(tmp.file("cal/" + rig.cameras[0].name + ".cal")));
  Rig back = importRig("humaneva", tmp.file("cal"));
  REQUIRE(back.cameras.size() == rig.cameras.size());
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    back.cameras[c].width = rig.cameras[c].width;  // .cal has no size
    back.cameras[c].height = rig.cameras[c].height;
  }
  CHECK(largestProjectionGap(rig, back, samplePoints({0, 0, 0}, 300)) <= 1e-6);
  CHECK_THROWS_WITH(importRig("humaneva", tmp.file("nothing")), Catch::Contains("not a folder"));
}

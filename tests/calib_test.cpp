// Calibration (calib/): chessboard detection, Zhang intrinsics, rig extrinsics and the rig check,
// on chessboard images rendered from known cameras (calib/board_renderer.h), so the truth is the
// rig the images were rendered from.

#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <opencv2/imgcodecs.hpp>

#include "scene.h"
#include "voxcap/calib/board.h"
#include "voxcap/calib/board_renderer.h"
#include "voxcap/calib/intrinsics.h"
#include "voxcap/calib/rig_calibration.h"
#include "voxcap/calib/rig_check.h"
#include "voxcap/calib/session.h"
#include "voxcap/calib/synthetic_session.h"
#include "voxcap/synth/rig_presets.h"

namespace fs = std::filesystem;
using namespace voxcap;

namespace {

BoardSpec board() {
  BoardSpec spec;
  spec.inner_corners = {9, 6};
  spec.square_m = 0.15;
  return spec;
}

double angleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle() * 180.0 / M_PI;
}

// A session of the he4 preset, rendered once and kept in the build tree for the test cases that
// need it (ctest runs each case in its own process): rendered under a temporary name, then renamed,
// so two processes rendering at once do not see half a session. Bump the name when the renderer or
// the session's layout changes.
const std::string& he4Session() {
  static const std::string path = [] {
    const fs::path done = fs::absolute("calib-session-he4-seed7-v6");
    if (fs::exists(done / "complete")) return done.string();
    const fs::path tmp = done.string() + ".tmp" + std::to_string(::getpid());
    fs::remove_all(tmp);
    writeSyntheticSession(rigPreset("he4"), board(), tmp.string(), 30, 7, 8);
    std::ofstream(tmp / "complete") << "ok\n";
    std::error_code ec;
    fs::rename(tmp, done, ec);  // fails if another process got there first: use theirs
    if (ec) fs::remove_all(tmp);
    return done.string();
  }();
  return path;
}

}  // namespace

TEST_CASE("board patterns are read and their symmetry known", "[calib]") {
  CHECK(BoardSpec::parsePattern("9x6") == cv::Size(9, 6));
  CHECK_THROWS_WITH(BoardSpec::parsePattern("9-6"),
                    Catch::Contains("expected COLSxROWS of inner corners"));
  CHECK_THROWS_WITH(BoardSpec::parsePattern("1x6"), Catch::Contains("9x6"));
  BoardSpec s = board();
  CHECK_FALSE(s.symmetric());
  s.inner_corners = {8, 6};
  CHECK(s.symmetric());
  CHECK(board().objectPoints().size() == 54);
  CHECK(board().objectPoints()[10].x == Approx(0.15));
  CHECK(board().objectPoints()[10].y == Approx(0.15));
}

TEST_CASE("corners of a rendered board are found where the camera projects them, in board order",
          "[calib]") {
  Camera cam = Camera::lookAt("C1", {0, -3, 1.2}, {0, 0, 1.2}, 600, 656, 490);
  cam.dist = {-0.15, 0.05, 0, 0, 0};
  const BoardSpec spec = board();
  for (double roll : {0.0, 30.0, 180.0}) {
    // The board upright facing the camera (its z away from it), turned by `roll` in its plane.
    Rigid3d world_from_board;
    const Eigen::Matrix3d facing = (Eigen::Matrix3d() << 1, 0, 0, 0, 0, 1, 0, -1, 0).finished();
    world_from_board.rotation =
        facing * Eigen::AngleAxisd(roll * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    world_from_board.translation =
        Eigen::Vector3d(0, 0, 1.2) - world_from_board.rotation * Eigen::Vector3d(0.6, 0.375, 0);
    const cv::Mat img = renderBoard(cam, spec, world_from_board);
    const std::vector<cv::Point2f> corners = findBoardCorners(img, spec);
    INFO("roll " << roll);
    REQUIRE(corners.size() == 54);
    const auto object = spec.objectPoints();
    double worst = 0, sum = 0;
    Eigen::Vector2d mean_d = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const Eigen::Vector2d p =
          *cam.project(world_from_board * Eigen::Vector3d(object[i].x, object[i].y, 0));
      // OpenCV's pixel centres are voxcap's (core/camera.h).
      const double e = (p - Eigen::Vector2d(corners[i].x, corners[i].y)).norm();
      mean_d += p - Eigen::Vector2d(corners[i].x, corners[i].y);
      worst = std::max(worst, e);
      sum += e;
    }
    // No offset on average (the pixel convention: half a pixel if the renderer and OpenCV
    // disagreed), and each corner within the detector's own scatter, which depends on where the
    // corners fall within their pixels.
    CHECK((mean_d / corners.size()).norm() < 0.05);
    CHECK(sum / corners.size() < 0.25);
    CHECK(worst < 0.35);
  }
}

TEST_CASE("Zhang intrinsics recover focal length, principal point and distortion", "[calib]") {
  const Rig truth = rigPreset("he4");
  const CalibrationFolder folder = scanCalibrationFolder(he4Session());
  for (const Camera& cam : {truth.cameras[0], truth.cameras[1]}) {  // C2 has lens distortion
    const IntrinsicsResult r =
        calibrateIntrinsics(cam.name, folder.intrinsics.at(cam.name), board());
    INFO(r.report());
    CHECK(r.rms_px < 0.2);
    CHECK(std::abs(r.camera.K(0, 0) / cam.K(0, 0) - 1) < 0.01);
    CHECK(std::abs(r.camera.K(1, 1) / cam.K(1, 1) - 1) < 0.01);
    CHECK(std::abs(r.camera.K(0, 2) - cam.K(0, 2)) < 0.01 * cam.width);
    CHECK(std::abs(r.camera.K(1, 2) - cam.K(1, 2)) < 0.01 * cam.height);
    // The whole model: a point 80% of the way out to the image's corner lands within 2 px.
    Camera calibrated = cam;
    calibrated.K = r.camera.K;
    calibrated.dist = r.camera.dist;
    const Eigen::Vector3d edge =
        cam.cam_from_world.inverse() * Eigen::Vector3d(0.4, 0.3, 1.0);  // 80% out to the corner
    CHECK((*calibrated.project(edge) - *cam.project(edge)).norm() < 2.0);
    CHECK(r.views.size() + r.rejected.size() + r.not_found.size() == 30);
    CHECK(r.views.size() >= 27);
  }
}

TEST_CASE("the rig's extrinsics come out within 1 degree and 1 cm, Z up on the floor board",
          "[calib]") {
  const Rig truth = rigPreset("he4");
  const SessionResult r = calibrateSession(he4Session(), board());
  INFO(r.report());
  REQUIRE(r.rig.rig.cameras.size() == 4);
  for (const Camera& cam : truth.cameras) {
    const Camera& got = r.rig.rig.cameras[r.rig.rig.cameraIndex(cam.name)];
    INFO("camera " << cam.name);
    CHECK(angleDeg(got.cam_from_world.rotation, cam.cam_from_world.rotation) < 1.0);
    CHECK((got.centre() - cam.centre()).norm() < 0.01);
    WARN("calibrated " << cam.name << ": centre off by "
                       << (got.centre() - cam.centre()).norm() * 1000 << " mm, axes by "
                       << angleDeg(got.cam_from_world.rotation, cam.cam_from_world.rotation)
                       << " degrees");
    CHECK(std::abs(got.K(0, 0) / cam.K(0, 0) - 1) < 0.01);
    CHECK(r.rig.rms_px.at(cam.name) < 0.3);
  }
}

TEST_CASE("a camera that does not see the floor board is chained in through shared views",
          "[calib]") {
  test::TempDir dir;
  fs::copy(he4Session(), dir.file("s"), fs::copy_options::recursive);
  fs::remove(dir.file("s/floor/C3.png"));
  const Rig truth = rigPreset("he4");
  // Intrinsics from the truth, to look at the chaining alone.
  const SessionResult r = calibrateSession(dir.file("s"), board(), {}, truth.cameras);
  CHECK(r.intrinsics.empty());
  INFO(r.report());
  CHECK_THAT(r.report(), Catch::Contains("C3: chained through"));
  const Camera& c3 = r.rig.rig.cameras[r.rig.rig.cameraIndex("C3")];
  CHECK(angleDeg(c3.cam_from_world.rotation, truth.cameras[2].cam_from_world.rotation) < 1.0);
  CHECK((c3.centre() - truth.cameras[2].centre()).norm() < 0.01);
  // Without the shared views C3 cannot be placed, and the error says what to record.
  fs::remove_all(dir.file("s/views"));
  CHECK_THROWS_WITH(
      calibrateSession(dir.file("s"), board(), {}, truth.cameras),
      Catch::Contains("camera(s) C3 see neither the floor board nor a board view shared"));
}

TEST_CASE("calibrate check passes the true rig and names a camera that moved", "[calib]") {
  Rig rig = rigPreset("he4");
  const RigCheck good = checkRig(rig, he4Session(), board());
  INFO(good.report());
  for (const auto& [cam, rms] : good.camera_rms_px) CHECK(rms < 0.3);
  CHECK(good.camera_rms_px.size() == 4);
  CHECK(good.warnings.empty());
  // Pan C2 by half a degree about its own centre (a knock on the tripod head).
  Camera& c2 = rig.cameras[1];
  const Eigen::Vector3d centre = c2.centre();
  c2.cam_from_world.rotation =
      Eigen::AngleAxisd(0.5 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix() *
      c2.cam_from_world.rotation;
  c2.cam_from_world.translation = -(c2.cam_from_world.rotation * centre);
  const RigCheck moved = checkRig(rig, he4Session(), board());
  CHECK(moved.camera_rms_px.at("C2") > 1.0);
  CHECK_THAT(moved.report(),
             Catch::Contains("camera C2 reprojects the board") && Catch::Contains("has it moved"));
}

TEST_CASE("common calibration mistakes get messages that say what to fix", "[calib]") {
  const CalibrationFolder folder = scanCalibrationFolder(he4Session());
  const std::vector<std::string>& images = folder.intrinsics.at("C1");
  SECTION("the squares counted instead of the inner corners") {
    BoardSpec squares = board();
    squares.inner_corners = {10, 7};
    CHECK_THROWS_WITH(calibrateIntrinsics("C1", {images.begin(), images.begin() + 5}, squares),
                      Catch::Contains("found in 0 of 5 images") && Catch::Contains("view_00.png") &&
                          Catch::Contains("A board of 9x6 inner corners is found there"));
  }
  SECTION("too few views") {
    const IntrinsicsResult r =
        calibrateIntrinsics("C1", {images.begin(), images.begin() + 6}, board());
    CHECK_THAT(r.report(), Catch::Contains("only 6 usable views"));
  }
  SECTION("a symmetric board") {
    BoardSpec sym = board();
    sym.inner_corners = {8, 6};
    const Camera cam = rigPreset("he4").cameras[0];
    std::vector<BoardView> views;
    for (int i = 0; i < 5; ++i) {
      Rigid3d cam_from_board;
      cam_from_board.rotation =
          Eigen::AngleAxisd(0.3 * (i - 2), Eigen::Vector3d::UnitY()).toRotationMatrix();
      cam_from_board.translation = Eigen::Vector3d(-0.5 + 0.1 * i, -0.4, 3.0);
      const Rigid3d world_from_cam = cam.cam_from_world.inverse();
      const Rigid3d world_from_board{world_from_cam.rotation * cam_from_board.rotation,
                                     world_from_cam * cam_from_board.translation};
      views.push_back({"sym_" + std::to_string(i),
                       findBoardCorners(renderBoard(cam, sym, world_from_board), sym)});
      REQUIRE(views.back().corners.size() == 48);
    }
    const IntrinsicsResult r = calibrateFromViews("C1", {656, 490}, views, sym);
    CHECK_THAT(r.report(),
               Catch::Contains("is symmetric") && Catch::Contains("one even and one odd"));
  }
  SECTION("square size in millimetres instead of metres") {
    BoardSpec mm = board();
    mm.square_m = 150;
    const SessionResult r = calibrateSession(he4Session(), mm, {}, rigPreset("he4").cameras);
    CHECK_THAT(r.report(), Catch::Contains("is --square the side of one square in metres"));
  }
  SECTION("an outlier view is rejected") {
    std::vector<BoardView> views;
    for (const std::string& path : images)
      views.push_back({path, findBoardCorners(cv::imread(path, cv::IMREAD_GRAYSCALE), board())});
    for (cv::Point2f& p : views[3].corners)
      p +=
          cv::Point2f(static_cast<float>(std::sin(p.y) * 4), static_cast<float>(std::cos(p.x) * 4));
    const IntrinsicsResult r = calibrateFromViews("C1", {656, 490}, views, board());
    REQUIRE(r.rejected.size() == 1);
    CHECK(r.rejected[0].name == images[3]);
    CHECK(r.rms_px < 0.2);
  }
  CHECK_THROWS_WITH(scanCalibrationFolder(he4Session() + "/intrinsics"),
                    Catch::Contains("floor: not found"));
}

TEST_CASE("a ChArUco board calibrates intrinsics too, and counts when only partly in view",
          "[calib][charuco]") {
  const BoardSpec spec = BoardSpec::charuco({10, 7}, 0.15, 0.11, "DICT_5X5_100");
  CHECK(spec.inner_corners == cv::Size(9, 6));
  CHECK_FALSE(spec.symmetric());
  CHECK_THROWS_WITH(BoardSpec::charuco({10, 7}, 0.15, 0.11, "DICT_9X9_1"),
                    Catch::Contains("valid: DICT_4X4_50"));
  CHECK_THROWS_WITH(BoardSpec::charuco({30, 20}, 0.15, 0.11, "DICT_4X4_50"),
                    Catch::Contains("more than DICT_4X4_50 holds"));
  const Camera cam = rigPreset("he4").cameras[1];  // with lens distortion
  // Half the board outside the image: the corners that are seen are found, the others are NaN.
  Rigid3d cam_from_board;
  cam_from_board.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  cam_from_board.translation = Eigen::Vector3d(0.1, -0.5, 2.2);
  const Rigid3d world_from_cam = cam.cam_from_world.inverse();
  const Rigid3d world_from_board{world_from_cam.rotation * cam_from_board.rotation,
                                 world_from_cam * cam_from_board.translation};
  const std::vector<cv::Point2f> corners =
      findBoardCorners(renderBoard(cam, spec, world_from_board), spec);
  REQUIRE(corners.size() == 54);
  const int seen = cornersSeen(corners);
  CHECK(seen >= 12);
  CHECK(seen < 54);
  const auto object = spec.objectPoints();
  double worst = 0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (!cornerSeen(corners[i])) continue;
    const Eigen::Vector2d p =
        *cam.project(world_from_board * Eigen::Vector3d(object[i].x, object[i].y, 0));
    worst = std::max(worst, (p - Eigen::Vector2d(corners[i].x, corners[i].y)).norm());
  }
  CHECK(worst < 0.5);

  test::TempDir dir;
  Rig one;
  one.cameras = {cam};
  writeSyntheticSession(one, spec, dir.file("s"), 15, 3, 0);
  const IntrinsicsResult r = calibrateIntrinsics(
      cam.name, scanCalibrationFolder(dir.file("s")).intrinsics.at(cam.name), spec);
  INFO(r.report());
  CHECK(r.views.size() >= 12);
  CHECK(std::abs(r.camera.K(0, 0) / cam.K(0, 0) - 1) < 0.01);
  CHECK(std::abs(r.camera.K(0, 2) - cam.K(0, 2)) < 0.01 * cam.width);
  CHECK(std::abs(r.camera.K(1, 2) - cam.K(1, 2)) < 0.01 * cam.height);
  WARN("ChArUco intrinsics of " << cam.name << ": fx " << r.camera.K(0, 0) << " (true "
                                << cam.K(0, 0) << "), RMS " << r.rms_px << " px");
}

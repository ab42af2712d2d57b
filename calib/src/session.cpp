#include "voxcap/calib/session.h"

#include <spdlog/spdlog.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <random>
#include <set>
#include <sstream>

#include "pose_refinement.h"
#include "voxcap/calib/board_renderer.h"
#include "voxcap/core/error.h"
#include "voxcap/io/frame_source.h"

namespace fs = std::filesystem;

namespace voxcap {
namespace {

bool isImage(const fs::path& p) {
  const std::string e = p.extension().string();
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".PNG" || e == ".JPG" || e == ".bmp" || e == ".tif";
}

std::map<std::string, std::string> imagesByCamera(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && isImage(e.path())) out[e.path().stem().string()] = e.path().string();
  return out;
}

void writeImage(const fs::path& path, const cv::Mat& img) {
  fs::create_directories(path.parent_path());
  if (!cv::imwrite(path.string(), img)) throw fileError(path.string(), "cannot be written");
}

Rigid3d compose(const Rigid3d& a_from_b, const Rigid3d& b_from_c) {
  return {a_from_b.rotation * b_from_c.rotation, a_from_b.rotation * b_from_c.translation + a_from_b.translation};
}

// The board's outline (with its border) inside the image, `margin` px from the edges?
bool boardInView(const Camera& cam, const BoardSpec& spec, const Rigid3d& world_from_board, double margin) {
  const cv::Rect2d o = spec.outline();
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(o.x, o.y, 0), Eigen::Vector3d(o.x + o.width, o.y, 0),
                                   Eigen::Vector3d(o.x, o.y + o.height, 0), Eigen::Vector3d(o.x + o.width, o.y + o.height, 0)}) {
    const auto p = cam.project(world_from_board * c);
    if (!p || p->x() < margin || p->y() < margin || p->x() > cam.width - margin || p->y() > cam.height - margin) return false;
  }
  return true;
}

Eigen::Matrix3d rotationXYZ(double ax, double ay, double az) {
  return (Eigen::AngleAxisd(az, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ay, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(ax, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

void drawAxes(cv::Mat& img, const Camera& cam) {
  const auto o = cam.project(Eigen::Vector3d::Zero());
  if (!o) return;
  const cv::Scalar colours[3] = {{0, 0, 255}, {0, 200, 0}, {255, 0, 0}};
  for (int a = 0; a < 3; ++a) {
    const auto e = cam.project(0.5 * Eigen::Vector3d::Unit(a));
    if (!e) continue;
    cv::line(img, {static_cast<int>(o->x()), static_cast<int>(o->y())}, {static_cast<int>(e->x()), static_cast<int>(e->y())},
             colours[a], 2, cv::LINE_AA);
    cv::putText(img, std::string(1, "xyz"[a]), {static_cast<int>(e->x()) + 4, static_cast<int>(e->y())}, cv::FONT_HERSHEY_SIMPLEX,
                0.6, colours[a], 2);
  }
}

}  // namespace

CalibrationFolder scanCalibrationFolder(const std::string& dir) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw fileError(dir, "calibration folder not found");
  CalibrationFolder f;
  if (fs::is_directory(root / "intrinsics"))
    for (const auto& cam : fs::directory_iterator(root / "intrinsics")) {
      if (!cam.is_directory()) continue;
      std::vector<std::string> images = framesOfFolder(cam.path().string());
      images.erase(std::remove(images.begin(), images.end(), std::string()), images.end());
      if (!images.empty()) f.intrinsics[cam.path().filename().string()] = images;
    }
  if (!fs::is_directory(root / "floor"))
    throw fileError((root / "floor").string(), "not found: the floor view (the board lying on the floor, one image per camera "
                                               "named <camera>.png) defines the world frame. Layout: intrinsics/<camera>/*.png, "
                                               "floor/<camera>.png, optional views/<name>/<camera>.png");
  f.floor = imagesByCamera(root / "floor");
  if (fs::is_directory(root / "views"))
    for (const auto& v : fs::directory_iterator(root / "views"))
      if (v.is_directory()) f.views[v.path().filename().string()] = imagesByCamera(v.path());
  return f;
}

RigView detectRigView(const std::string& name, const std::map<std::string, std::string>& images, const BoardSpec& spec) {
  RigView view;
  view.name = name;
  for (const auto& [cam, path] : images) {
    const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (img.empty()) throw fileError(path, "unreadable or corrupt image");
    std::vector<cv::Point2f> corners = findBoardCorners(img, spec);
    if (corners.empty()) spdlog::info("calibrate: view {}: board not found in {}", name, path);
    else view.corners[cam] = corners;
  }
  return view;
}

SessionResult calibrateSession(const std::string& dir, const BoardSpec& spec, const IntrinsicsOptions& options,
                               const std::vector<Camera>& known, const std::string& overlay_dir) {
  const CalibrationFolder folder = scanCalibrationFolder(dir);
  SessionResult result;
  std::vector<Camera> cameras;
  std::set<std::string> names;
  for (const auto& [cam, _] : folder.floor) names.insert(cam);
  for (const auto& [cam, _] : folder.intrinsics) names.insert(cam);
  for (const auto& [view, images] : folder.views)
    for (const auto& [cam, _] : images) names.insert(cam);
  for (const std::string& name : names) {
    const auto k = std::find_if(known.begin(), known.end(), [&](const Camera& c) { return c.name == name; });
    if (k != known.end()) {
      cameras.push_back(*k);
      continue;
    }
    const auto it = folder.intrinsics.find(name);
    if (it == folder.intrinsics.end())
      throw fileError((fs::path(dir) / "intrinsics" / name).string(),
                      "not found: camera " + name + " appears in the board views but has no intrinsics images (or give "
                      "its intrinsics with --intrinsics rig.yaml)");
    spdlog::info("calibrate: camera {}: {} intrinsics images", name, it->second.size());
    result.intrinsics.push_back(calibrateIntrinsics(name, it->second, spec, options));
    cameras.push_back(result.intrinsics.back().camera);
  }
  const RigView floor = detectRigView("floor", folder.floor, spec);
  std::vector<RigView> views;
  for (const auto& [name, images] : folder.views) views.push_back(detectRigView(name, images, spec));
  result.rig = calibrateRig(cameras, floor, views, spec);
  if (!overlay_dir.empty())
    for (const Camera& cam : result.rig.rig.cameras) {
      const auto it = folder.floor.find(cam.name);
      if (it == folder.floor.end()) continue;
      cv::Mat img = cv::imread(it->second, cv::IMREAD_COLOR);
      drawAxes(img, cam);
      writeImage(fs::path(overlay_dir) / ("floor_axes_" + cam.name + ".png"), img);
    }
  return result;
}

std::string SessionResult::report() const {
  std::string out;
  for (const IntrinsicsResult& r : intrinsics) out += r.report();
  out += "rig:\n" + rig.report();
  return out;
}

RigCheck checkRig(const Rig& rig, const std::string& dir, const BoardSpec& spec, double tolerance_px) {
  const CalibrationFolder folder = scanCalibrationFolder(dir);
  std::vector<RigView> views{detectRigView("floor", folder.floor, spec)};
  for (const auto& [name, images] : folder.views) views.push_back(detectRigView(name, images, spec));
  RigCheck check;
  std::map<std::string, std::pair<double, int>> sums;
  for (const RigView& v : views) {
    std::vector<std::pair<const Camera*, const std::vector<cv::Point2f>*>> obs;
    for (const auto& [name, corners] : v.corners) {
      const int c = rig.cameraIndex(name);
      if (c < 0) {
        check.warnings.push_back("view " + v.name + ": camera " + name + " is not in the rig");
        continue;
      }
      obs.push_back({&rig.cameras[c], &corners});
    }
    if (obs.empty()) continue;
    if (obs.size() == 1)
      check.warnings.push_back("view " + v.name + " is seen by camera " + obs[0].first->name + " only: not used");
    // Each camera against the board where the other cameras put it: a camera that moved cannot
    // pull the board towards itself.
    const std::vector<cv::Point3f> object = spec.objectPoints();
    for (std::size_t k = 0; k < obs.size() && obs.size() > 1; ++k) {
      std::vector<std::pair<const Camera*, const std::vector<cv::Point2f>*>> others;
      for (std::size_t i = 0; i < obs.size(); ++i)
        if (i != k) others.push_back(obs[i]);
      std::vector<Rigid3d> pose{compose(others[0].first->cam_from_world.inverse(), boardPoseInCamera(*others[0].first, *others[0].second, spec))};
      calib_detail::refinePoses(pose, {false}, [&](const std::vector<Rigid3d>& p, std::vector<double>& r) {
        r.clear();
        for (const auto& [cam, corners] : others)
          for (std::size_t i = 0; i < corners->size(); ++i) {
            if (!cornerSeen((*corners)[i])) continue;
            const auto px = cam->project(p[0] * Eigen::Vector3d(object[i].x, object[i].y, object[i].z));
            r.push_back(px ? px->x() - 0.5 - (*corners)[i].x : 1e3);
            r.push_back(px ? px->y() - 0.5 - (*corners)[i].y : 1e3);
          }
      });
      const double e = reprojectionRms(*obs[k].first, pose[0], *obs[k].second, spec);
      check.entries.push_back({v.name, obs[k].first->name, e});
      sums[obs[k].first->name].first += e * e;
      sums[obs[k].first->name].second += 1;
    }
  }
  if (check.entries.empty()) {
    std::string hint;
    if (!folder.floor.empty()) {
      const std::vector<std::string> other = patternsFoundInstead(cv::imread(folder.floor.begin()->second, cv::IMREAD_GRAYSCALE), spec);
      if (!other.empty()) hint = "; a board of " + other[0] + " inner corners is found in " + folder.floor.begin()->second + ": is --pattern right?";
    }
    throw fileError(dir, "the board (" + spec.text() + ") is found in no floor or view image seen by two cameras" + hint);
  }
  for (const auto& [name, s] : sums) {
    check.camera_rms_px[name] = std::sqrt(s.first / s.second);
    if (check.camera_rms_px[name] > tolerance_px)
      check.warnings.push_back("camera " + name + " reprojects the board " + std::to_string(check.camera_rms_px[name]) +
                               " px off (tolerance " + std::to_string(tolerance_px) +
                               " px): has it moved or been refocused since calibration?");
  }
  for (const Camera& cam : rig.cameras)
    if (!sums.count(cam.name)) check.warnings.push_back("camera " + cam.name + " sees the board in no view: not checked");
  return check;
}

std::string RigCheck::report() const {
  std::ostringstream out;
  char buf[160];
  for (const Entry& e : entries) {
    std::snprintf(buf, sizeof(buf), "  view %-12s camera %-8s %.3f px\n", e.view.c_str(), e.camera.c_str(), e.rms_px);
    out << buf;
  }
  for (const auto& [name, rms] : camera_rms_px) {
    std::snprintf(buf, sizeof(buf), "camera %s: RMS reprojection error %.3f px\n", name.c_str(), rms);
    out << buf;
  }
  for (const std::string& w : warnings) out << "warning: " << w << "\n";
  return out.str();
}

void writeSyntheticSession(const Rig& rig, const BoardSpec& spec, const std::string& dir, int views_per_camera,
                           unsigned seed, int shared_views) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const fs::path root(dir);
  const cv::Rect2d outline = spec.outline();
  const Eigen::Vector3d centre_on_board(outline.x + outline.width / 2, outline.y + outline.height / 2, 0);
  char name[64];
  // Intrinsics: the board held in front of each camera, tilted, all over the image as a careful
  // user does it: the views go round a 3 x 3 grid of image regions, the corners included, the
  // board moved in towards the middle until it fits in the image.
  for (const Camera& cam : rig.cameras) {
    const Rigid3d world_from_cam = cam.cam_from_world.inverse();
    for (int v = 0; v < views_per_camera; ++v) {
      const double cell_x = (v % 3) / 2.0, cell_y = ((v / 3) % 3) / 2.0;  // 0, 0.5, 1
      const double depth = 2.2 + 1.6 * u(rng);
      for (int attempt = 0; attempt < 200; ++attempt) {
        const double reach = std::max(0.05, 0.42 - 0.002 * attempt);
        const Eigen::Vector2d px(cam.width * (0.5 + reach * (2 * cell_x - 1) + 0.04 * (u(rng) - 0.5)),
                                 cam.height * (0.5 + reach * (2 * cell_y - 1) + 0.04 * (u(rng) - 0.5)));
        const Eigen::Vector2d xn = cam.undistortPixel(px);
        Rigid3d cam_from_board;
        cam_from_board.rotation = rotationXYZ((u(rng) - 0.5) * 1.4, (u(rng) - 0.5) * 1.4, (u(rng) - 0.5) * 0.8);
        cam_from_board.translation = Eigen::Vector3d(xn.x(), xn.y(), 1.0) * depth - cam_from_board.rotation * centre_on_board;
        const Rigid3d world_from_board = compose(world_from_cam, cam_from_board);
        if (!boardInView(cam, spec, world_from_board, 4)) continue;
        std::snprintf(name, sizeof(name), "view_%02d.png", v);
        writeImage(root / "intrinsics" / cam.name / name, renderBoard(cam, spec, world_from_board));
        break;
      }
    }
  }
  // The floor: the board face up with its first corner at the world origin, x along world x.
  Rigid3d floor;
  floor.rotation = Eigen::Vector3d(1, -1, -1).asDiagonal();
  for (const Camera& cam : rig.cameras) writeImage(root / "floor" / (cam.name + ".png"), renderBoard(cam, spec, floor));
  // Shared views: the board upright near the middle of the volume, facing two neighbouring cameras.
  const int n = static_cast<int>(rig.cameras.size());
  for (int v = 0; v < shared_views && n > 1; ++v) {
    const Camera& a = rig.cameras[v % n];
    const Camera& b = rig.cameras[(v + 1) % n];
    const Eigen::Vector3d middle(0.6 * (u(rng) - 0.5), 0.6 * (u(rng) - 0.5), 1.0 + 0.4 * u(rng));
    Eigen::Vector3d towards = 0.5 * (a.centre() + b.centre()) - middle;
    towards.z() = 0;
    towards.normalize();
    Rigid3d board;
    const Eigen::Vector3d z = -towards, y = -Eigen::Vector3d::UnitZ(), x = y.cross(z);
    board.rotation.col(0) = x;
    board.rotation.col(1) = y;
    board.rotation.col(2) = z;
    board.translation = middle - board.rotation * centre_on_board;
    std::snprintf(name, sizeof(name), "view_%02d", v);
    for (const Camera& cam : rig.cameras)
      if (boardInView(cam, spec, board, 1) && (board.inverse() * cam.centre()).z() < 0)  // in view, from the front
        writeImage(root / "views" / name / (cam.name + ".png"), renderBoard(cam, spec, board));
  }
}

}  // namespace voxcap

#include "voxcap/calib/session.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "detail.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/core/error.h"
#include "voxcap/io/frame_source.h"

namespace fs = std::filesystem;

namespace voxcap {
namespace {

std::map<std::string, std::string> imagesByCamera(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && isImageFile(e.path().string()))
      out[e.path().stem().string()] = e.path().string();
  return out;
}

void drawAxes(cv::Mat& img, const Camera& cam) {
  const auto o = cam.project(Eigen::Vector3d::Zero());
  if (!o) return;
  const cv::Scalar colours[3] = {{0, 0, 255}, {0, 200, 0}, {255, 0, 0}};
  for (int a = 0; a < 3; ++a) {
    const auto e = cam.project(0.5 * Eigen::Vector3d::Unit(a));
    if (!e) continue;
    cv::line(img, {static_cast<int>(o->x()), static_cast<int>(o->y())},
             {static_cast<int>(e->x()), static_cast<int>(e->y())}, colours[a], 2, cv::LINE_AA);
    cv::putText(img, std::string(1, "xyz"[a]),
                {static_cast<int>(e->x()) + 4, static_cast<int>(e->y())}, cv::FONT_HERSHEY_SIMPLEX,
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
    throw fileError(
        (root / "floor").string(),
        "not found: the floor view (the board lying on the floor, one image per camera "
        "named <camera>.png) defines the world frame. Layout: intrinsics/<camera>/*.png, "
        "floor/<camera>.png, optional views/<name>/<camera>.png");
  f.floor = imagesByCamera(root / "floor");
  if (fs::is_directory(root / "views"))
    for (const auto& v : fs::directory_iterator(root / "views"))
      if (v.is_directory()) f.views[v.path().filename().string()] = imagesByCamera(v.path());
  return f;
}

RigView detectRigView(const std::string& name, const std::map<std::string, std::string>& images,
                      const BoardSpec& spec) {
  RigView view;
  view.name = name;
  for (const auto& [cam, path] : images) {
    const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (img.empty()) throw fileError(path, "unreadable or corrupt image");
    std::vector<cv::Point2f> corners = findBoardCorners(img, spec);
    if (corners.empty())
      spdlog::info("calibrate: view {}: board not found in {}", name, path);
    else
      view.corners[cam] = corners;
  }
  return view;
}

std::vector<RigView> detectRigViews(const CalibrationFolder& folder, const BoardSpec& spec) {
  std::vector<RigView> views{detectRigView("floor", folder.floor, spec)};
  for (const auto& [name, images] : folder.views)
    views.push_back(detectRigView(name, images, spec));
  return views;
}

SessionResult calibrateSession(const std::string& dir, const BoardSpec& spec,
                               const IntrinsicsOptions& options, const std::vector<Camera>& known,
                               const std::string& overlay_dir) {
  const CalibrationFolder folder = scanCalibrationFolder(dir);
  SessionResult result;
  std::vector<Camera> cameras;
  std::set<std::string> names;
  for (const auto& [cam, _] : folder.floor) names.insert(cam);
  for (const auto& [cam, _] : folder.intrinsics) names.insert(cam);
  for (const auto& [view, images] : folder.views)
    for (const auto& [cam, _] : images) names.insert(cam);
  for (const std::string& name : names) {
    const auto k =
        std::find_if(known.begin(), known.end(), [&](const Camera& c) { return c.name == name; });
    if (k != known.end()) {
      cameras.push_back(*k);
      continue;
    }
    const auto it = folder.intrinsics.find(name);
    if (it == folder.intrinsics.end())
      throw fileError((fs::path(dir) / "intrinsics" / name).string(),
                      "not found: camera " + name +
                          " appears in the board views but has no intrinsics images (or give "
                          "its intrinsics with --intrinsics rig.yaml)");
    spdlog::info("calibrate: camera {}: {} intrinsics images", name, it->second.size());
    result.intrinsics.push_back(calibrateIntrinsics(name, it->second, spec, options));
    cameras.push_back(result.intrinsics.back().camera);
  }
  const std::vector<RigView> views = detectRigViews(folder, spec);
  result.rig = calibrateRig(cameras, views.front(), {views.begin() + 1, views.end()}, spec);
  if (!overlay_dir.empty())
    for (const Camera& cam : result.rig.rig.cameras) {
      const auto it = folder.floor.find(cam.name);
      if (it == folder.floor.end()) continue;
      cv::Mat img = cv::imread(it->second, cv::IMREAD_COLOR);
      drawAxes(img, cam);
      writeImageFile((fs::path(overlay_dir) / ("floor_axes_" + cam.name + ".png")).string(), img);
    }
  return result;
}

std::string SessionResult::report() const {
  std::string out;
  for (const IntrinsicsResult& r : intrinsics) out += r.report();
  out += "rig:\n" + rig.report();
  return out;
}

}  // namespace voxcap

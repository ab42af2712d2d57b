#include "voxcap/rig_formats/opencv_calib.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "format_support.h"
#include "opencv_yaml.h"
#include "voxcap/io/atomic_file.h"

namespace fs = std::filesystem;

namespace voxcap {
namespace {

Camera readCamera(const std::string& path, const std::string& name) {
  const YAML::Node root = opencvYaml::load(path);
  auto key = [&](std::initializer_list<const char*> keys, const char* what) {
    const std::string k = opencvYaml::firstKey(root, keys);
    if (k.empty()) {
      std::string list;
      for (const char* c : keys) list += (list.empty() ? "" : ", ") + std::string(c);
      throw fileError(path, std::string("missing ") + what + " (one of the keys " + list + ")");
    }
    return k;
  };
  Camera cam;
  cam.name = name;
  cam.K = opencvYaml::matrix3(opencvYaml::matrix(
      root, key({"camera_matrix", "K", "cameraMatrix"}, "the camera matrix"), 3, 3, path));
  const std::vector<double> d = opencvYaml::vector(
      root, key({"distortion_coefficients", "dist", "D", "distCoeffs"}, "the distortion"), {4, 5},
      path);
  for (size_t i = 0; i < d.size(); ++i) cam.dist[i] = d[i];
  const std::string r_key = key({"R", "rvec"}, "the rotation, world to camera");
  // Three numbers are a Rodrigues vector, nine a matrix (matrix() names any other count).
  const YAML::Node r_node = root[r_key];
  const YAML::Node r_data = r_node.IsMap() ? r_node["data"] : r_node;
  const bool vector = r_data && r_data.IsSequence() && r_data.size() == 3;
  if (vector) {
    const std::vector<double> r = opencvYaml::matrix(root, r_key, 3, 1, path);
    cam.cam_from_world.rotation =
        formatSupport::rotationFromRodrigues(Eigen::Vector3d(r[0], r[1], r[2]));
  } else {
    cam.cam_from_world.rotation = opencvYaml::matrix3(opencvYaml::matrix(root, r_key, 3, 3, path));
  }
  const std::vector<double> t = opencvYaml::matrix(
      root, key({"T", "t", "tvec"}, "the translation, world to camera (metres)"), 3, 1, path);
  cam.cam_from_world.translation = Eigen::Vector3d(t[0], t[1], t[2]);
  const std::string w_key = opencvYaml::firstKey(root, {"image_width", "width"});
  const std::string h_key = opencvYaml::firstKey(root, {"image_height", "height"});
  if (w_key.empty() || h_key.empty()) {
    formatSupport::sizeFromPrincipalPoint(cam);
    spdlog::warn(
        "{}: no image_width / image_height; taken with the principal point at the centre "
        "({}x{})",
        path, cam.width, cam.height);
  } else {
    const double w = opencvYaml::number(root, w_key, path, 0);
    const double h = opencvYaml::number(root, h_key, path, 0);
    if (!(w >= 1 && h >= 1 && w == std::floor(w) && h == std::floor(h)))
      throw fileError(path, "'" + w_key + "' and '" + h_key + "' must be positive whole numbers");
    cam.width = static_cast<int>(w);
    cam.height = static_cast<int>(h);
  }
  formatSupport::checkCamera(cam, path);
  return cam;
}

}  // namespace

Rig readOpenCvCalib(const std::string& folder) {
  if (!fs::is_directory(folder))
    throw fileError(folder, "not a folder (the opencv format is one <camera>.yml per camera)");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".yml" || ext == ".yaml") files.push_back(entry.path());
    if (ext == ".xml")
      throw fileError(entry.path().string(),
                      "FileStorage XML is not read; save the calibration as YAML (.yml)");
  }
  if (files.empty()) throw fileError(folder, "no <camera>.yml files");
  std::sort(files.begin(), files.end());
  Rig rig;
  for (const fs::path& f : files) rig.cameras.push_back(readCamera(f.string(), f.stem().string()));
  return rig;
}

void writeOpenCvCalib(const std::string& folder, const Rig& rig) {
  createOutputFolder(folder);
  for (const Camera& cam : rig.cameras) {
    opencvYaml::write((fs::path(folder) / (cam.name + ".yml")).string(), [&](cv::FileStorage& fs) {
      cv::Mat K, R, T;
      cv::eigen2cv(cam.K, K);
      cv::eigen2cv(cam.cam_from_world.rotation, R);
      cv::eigen2cv(cam.cam_from_world.translation, T);
      const cv::Mat dist(1, 5, CV_64F, const_cast<double*>(cam.dist.data()));
      fs.writeComment("R, T: world to camera, x_cam = R x_world + T (metres)");
      fs << "image_width" << cam.width << "image_height" << cam.height << "camera_matrix" << K
         << "distortion_coefficients" << dist << "R" << R << "T" << T;
    });
  }
}

}  // namespace voxcap

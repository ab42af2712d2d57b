#include "voxcap/rig_formats/easymocap_calib.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "format_support.h"
#include "opencv_yaml.h"
#include "voxcap/io/atomic_file.h"

namespace fs = std::filesystem;

namespace voxcap {

Rig readEasyMocapCalib(const std::string& folder) {
  const std::string intri_path = (fs::path(folder) / "intri.yml").string();
  const std::string extri_path = (fs::path(folder) / "extri.yml").string();
  const YAML::Node intri = opencvYaml::load(intri_path);
  const YAML::Node extri = opencvYaml::load(extri_path);
  const std::vector<std::string> names = opencvYaml::names(intri, "names", intri_path);
  const std::vector<std::string> extri_names = opencvYaml::names(extri, "names", extri_path);
  Rig rig;
  for (const std::string& name : names) {
    if (std::find(extri_names.begin(), extri_names.end(), name) == extri_names.end())
      throw fileError(extri_path, "camera '" + name + "' of intri.yml is missing from 'names'");
    Camera cam;
    cam.name = name;
    cam.K = opencvYaml::matrix3(opencvYaml::matrix(intri, "K_" + name, 3, 3, intri_path));
    const std::vector<double> d = opencvYaml::vector(intri, "dist_" + name, {4, 5}, intri_path);
    for (size_t i = 0; i < d.size(); ++i) cam.dist[i] = d[i];
    if (!opencvYaml::firstKey(extri, {("Rot_" + name).c_str()}).empty()) {
      cam.cam_from_world.rotation =
          opencvYaml::matrix3(opencvYaml::matrix(extri, "Rot_" + name, 3, 3, extri_path));
    } else {
      const std::vector<double> r = opencvYaml::matrix(extri, "R_" + name, 3, 1, extri_path);
      cam.cam_from_world.rotation =
          formatSupport::rotationFromRodrigues(Eigen::Vector3d(r[0], r[1], r[2]));
    }
    const std::vector<double> t = opencvYaml::matrix(extri, "T_" + name, 3, 1, extri_path);
    cam.cam_from_world.translation = Eigen::Vector3d(t[0], t[1], t[2]);
    formatSupport::sizeFromPrincipalPoint(cam);
    formatSupport::checkCamera(cam, extri_path + ": camera '" + name + "'");
    rig.cameras.push_back(cam);
  }
  formatSupport::checkUniqueNames(rig, intri_path);
  spdlog::warn(
      "{}: EasyMocap's files give no image size; each camera's is taken with its principal point "
      "at the centre (the first is {}x{}): check it against the videos, or give --image-size",
      folder, rig.cameras.front().width, rig.cameras.front().height);
  return rig;
}

void writeEasyMocapCalib(const std::string& folder, const Rig& rig) {
  createOutputFolder(folder);
  auto write = [&](const std::string& file, const auto& body) {
    opencvYaml::write((fs::path(folder) / file).string(), [&](cv::FileStorage& fs) {
      fs << "names"
         << "[";
      for (const Camera& cam : rig.cameras) fs << cam.name;
      fs << "]";
      for (const Camera& cam : rig.cameras) body(fs, cam);
    });
  };
  auto mat = [](const auto& m) {
    cv::Mat out;
    cv::eigen2cv(Eigen::MatrixXd(m), out);
    return out;
  };
  write("intri.yml", [&](cv::FileStorage& fs, const Camera& cam) {
    Eigen::Matrix<double, 1, 5> d;
    for (int i = 0; i < 5; ++i) d(i) = cam.dist[i];
    fs << "K_" + cam.name << mat(cam.K) << "dist_" + cam.name << mat(d);
  });
  write("extri.yml", [&](cv::FileStorage& fs, const Camera& cam) {
    const Eigen::Vector3d r = formatSupport::rodriguesFromRotation(cam.cam_from_world.rotation);
    fs << "R_" + cam.name << mat(r) << "Rot_" + cam.name << mat(cam.cam_from_world.rotation)
       << "T_" + cam.name << mat(cam.cam_from_world.translation);
  });
}

}  // namespace voxcap

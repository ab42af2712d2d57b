#include "voxcap/io/rig_io.h"

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <yaml-cpp/yaml.h>

#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/io/yaml_text.h"

namespace voxcap {
namespace {

// yaml-cpp reads rig.yaml (OpenCV 4.6's reader loops forever on some malformed files, found by
// scripts/fuzz.sh); cv::FileStorage still writes it, so OpenCV reads what we write.
double toNumber(const YAML::Node& n, bool* ok) {
  *ok = false;
  if (!n || !n.IsScalar()) return 0;
  const std::string text = n.Scalar();
  if (text == ".Nan" || text == ".nan" || text == ".NaN") {
    *ok = true;
    return std::nan("");
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  *ok = !text.empty() && end == text.c_str() + text.size();
  return v;
}

// Reads one map's keys, with `where` ("cameras[1] (C2)") in every message.
class KeyReader {
 public:
  KeyReader(const std::string& path, const YAML::Node& node, const std::string& where)
      : path_(path), node_(node), where_(where) {}

  Error error(const std::string& what) const { return fileError(path_, where_ + ": " + what); }

  YAML::Node require(const char* key) const {
    const YAML::Node n = node_[key];
    if (!n || n.IsNull()) throw error(std::string("missing key '") + key + "'");
    return n;
  }

  double number(const char* key) const {
    bool ok = false;
    const double v = toNumber(require(key), &ok);
    if (!ok) throw error(std::string("key '") + key + "' must be a number");
    if (!std::isfinite(v)) throw error(std::string("key '") + key + "' is not finite");
    return v;
  }

  // A rows x cols matrix: an !!opencv-matrix map (rows, cols, dt, data) or a plain list of numbers;
  // `allow_transpose` accepts a vector either way.
  std::vector<double> matrix(const char* key, int rows, int cols,
                             bool allow_transpose = false) const {
    const YAML::Node n = require(key);
    YAML::Node data = n;
    double nr = rows, nc = cols;
    if (n.IsMap()) {
      bool ok_r = false, ok_c = false;
      nr = toNumber(n["rows"], &ok_r);
      nc = toNumber(n["cols"], &ok_c);
      if (!ok_r || !ok_c)
        throw error(std::string("key '") + key + "' needs 'rows' and 'cols' (an !!opencv-matrix)");
      data.reset(n["data"]);  // rebind: `=` would overwrite the matrix node itself
    }
    const bool fits = (nr == rows && nc == cols) || (allow_transpose && nr == cols && nc == rows);
    auto shape = [](double v) {
      return v >= 0 && v < 1e6 ? std::to_string(static_cast<long>(v)) : std::string("?");
    };
    if (!fits)
      throw error(std::string("key '") + key + "' must be " + std::to_string(rows) + "x" +
                  std::to_string(cols) + ", got " + shape(nr) + "x" + shape(nc));
    if (!data || !data.IsSequence())
      throw error(std::string("key '") + key + "' is not a matrix (expected !!opencv-matrix)");
    std::vector<double> values;
    for (const YAML::Node& item : data) {
      bool ok = false;
      values.push_back(toNumber(item, &ok));
      if (!ok) throw error(std::string("key '") + key + "' has a non-number entry");
      if (!std::isfinite(values.back()))
        throw error(std::string("key '") + key + "' contains NaN or Inf");
    }
    if (static_cast<int>(values.size()) != rows * cols)
      throw error(std::string("key '") + key + "' must have " + std::to_string(rows * cols) +
                  " values, got " + std::to_string(values.size()));
    return values;  // row-major
  }

  Eigen::Vector3d vector3(const char* key) const {
    const std::vector<double> v = matrix(key, 3, 1, true);
    return {v[0], v[1], v[2]};
  }

 private:
  std::string path_;
  YAML::Node node_;
  std::string where_;
};

Camera readCamera(const std::string& path, const YAML::Node& node, int index) {
  std::string where = "cameras[" + std::to_string(index) + "]";
  if (!node.IsMap()) throw fileError(path, where + ": must be a map of camera keys");
  const YAML::Node name_node = node["name"];
  if (!name_node || !name_node.IsScalar() || name_node.Scalar().empty())
    throw fileError(path, where + ": missing key 'name'");
  Camera cam;
  cam.name = name_node.Scalar();
  where += " (" + cam.name + ")";
  KeyReader r(path, node, where);

  const double w = r.number("width"), h = r.number("height");
  if (w < 1 || h < 1 || w > 1e5 || h > 1e5 || w != std::floor(w) || h != std::floor(h))
    throw r.error("width and height must be positive integers");
  cam.width = static_cast<int>(w);
  cam.height = static_cast<int>(h);

  const std::vector<double> K = r.matrix("K", 3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) cam.K(i, j) = K[3 * i + j];
  if (cam.K(0, 0) <= 0 || cam.K(1, 1) <= 0) throw r.error("K must have positive focal lengths");
  if (cam.K(1, 0) != 0 || cam.K(2, 0) != 0 || cam.K(2, 1) != 0 || cam.K(2, 2) != 1)
    throw r.error("K must be upper triangular with K(2,2) = 1");

  const std::vector<double> dist = r.matrix("dist", 1, 5, true);
  for (int i = 0; i < 5; ++i) cam.dist[i] = dist[i];

  const std::vector<double> R = r.matrix("R", 3, 3);
  const std::vector<double> t = r.matrix("t", 3, 1, true);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) cam.cam_from_world.rotation(i, j) = R[3 * i + j];
    cam.cam_from_world.translation(i) = t[i];
  }
  const Eigen::Matrix3d& Rm = cam.cam_from_world.rotation;
  const double ortho = (Rm.transpose() * Rm - Eigen::Matrix3d::Identity()).norm();
  if (ortho > 1e-6)
    throw r.error("R is not orthonormal (|R^T R - I| = " + std::to_string(ortho) + ")");
  if (Rm.determinant() < 0) throw r.error("R is a reflection (det R = -1), not a rotation");
  return cam;
}

// OpenCV writes a "%YAML:1.0" directive, which is not YAML 1.2 syntax: it is dropped before parsing
// (the returned offset keeps yaml-cpp's line numbers those of the file).
std::string withoutOpenCvHeader(const std::string& text, int* lines_dropped) {
  *lines_dropped = 0;
  if (text.rfind("%YAML", 0) != 0) return text;
  const std::size_t eol = text.find('\n');
  const std::string header = text.substr(0, std::min(eol, text.find('\r')));
  if (header != "%YAML:1.0" && header != "%YAML:1.2" && header != "%YAML 1.0" &&
      header != "%YAML 1.2")
    throw Error("line 1: '" + header.substr(0, 40) + "' is not a YAML header (%YAML:1.0)");
  *lines_dropped = 1;
  return eol == std::string::npos ? "" : text.substr(eol + 1);
}

Rig parseRigYaml(const std::string& text, const std::string& path) {
  int dropped = 0;
  std::string body;
  try {
    body = withoutOpenCvHeader(text, &dropped);
  } catch (const Error& e) {
    throw fileError(path, e.what());
  }
  const YAML::Node root = parseYamlText(body, path, 1 + dropped);
  if (!root || !root.IsMap())
    throw fileError(path, "a rig.yaml is a map of keys (format, fps, cameras, ...)");
  const YAML::Node format = root["format"];
  if (!format || format.IsNull())
    throw fileError(path,
                    std::string("missing key 'format' (expected \"") + kDatasetFormat + "\")");
  if (!format.IsScalar() || format.Scalar() != kDatasetFormat)
    throw fileError(path, std::string("format must be \"") + kDatasetFormat + "\"");

  Rig rig;
  const KeyReader top(path, root, "top level");
  rig.fps = top.number("fps");
  if (rig.fps <= 0) throw fileError(path, "fps must be positive");
  if (root["frame_count"] && !root["frame_count"].IsNull()) {
    const double n = top.number("frame_count");
    if (n < 0 || n != std::floor(n) || n > 1e9)
      throw fileError(path, "frame_count must be a non-negative integer");
    rig.frame_count = static_cast<int>(n);
  }
  const YAML::Node cams = root["cameras"];
  if (!cams || cams.IsNull()) throw fileError(path, "missing key 'cameras'");
  if (!cams.IsSequence() || cams.size() == 0)
    throw fileError(path, "'cameras' must be a non-empty list");
  int index = 0;
  for (const YAML::Node& node : cams) {
    Camera cam = readCamera(path, node, index++);
    if (rig.cameraIndex(cam.name) >= 0)
      throw fileError(path, "camera name '" + cam.name + "' appears twice");
    rig.cameras.push_back(std::move(cam));
  }
  const YAML::Node volume = root["volume"];
  if (volume && !volume.IsNull()) {
    if (!volume.IsMap() || !volume["min"] || !volume["max"])
      throw fileError(path, "volume needs keys 'min' and 'max'");
    const KeyReader v(path, volume, "volume");
    Box3d box;
    box.min = v.vector3("min");
    box.max = v.vector3("max");
    if (!box.valid())
      throw fileError(path, "volume.max must be greater than volume.min on every axis");
    rig.volume = box;
    // Every camera must look at the volume: a camera with the volume behind it has R or t wrong
    // (often cam_from_world given as world_from_cam).
    const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
    for (const Camera& cam : rig.cameras)
      if (cam.toCamera(centre).z() <= 0)
        throw fileError(
            path,
            "camera '" + cam.name +
                "': the capture volume is behind it (its centre has z <= 0 "
                "in camera coordinates); R and t must map world to camera, x_cam = R x_world + t");
  }
  if (root["subject_height"] && !root["subject_height"].IsNull()) {
    const double h = top.number("subject_height");
    if (!(h > 0.5 && h < 3.0)) throw fileError(path, "subject_height must be in metres (0.5 .. 3)");
    rig.subject_height = h;
  }
  return rig;
}

}  // namespace

Rig readRig(const std::string& path) {
  if (!std::filesystem::exists(path)) throw fileError(path, "file not found");
  return parseRig(readTextFile(path, "cannot be read"), path);
}

Rig parseRig(const std::string& text, const std::string& path) {
  try {
    return parseRigYaml(text, path);
  } catch (const Error&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw fileError(path, std::string("not a valid rig.yaml: ") + e.what());
  }
}

void writeRig(const std::string& path, const Rig& rig) {
  AtomicFile out(path);
  {
    cv::FileStorage fs(out.tempPath(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw fileError(path, "cannot be written");
    fs << "format" << kDatasetFormat;
    fs << "fps" << rig.fps;
    fs << "frame_count" << rig.frame_count;
    if (rig.subject_height) fs << "subject_height" << *rig.subject_height;
    if (rig.volume) {
      fs << "volume"
         << "{";
      fs << "min"
         << "[" << rig.volume->min.x() << rig.volume->min.y() << rig.volume->min.z() << "]";
      fs << "max"
         << "[" << rig.volume->max.x() << rig.volume->max.y() << rig.volume->max.z() << "]";
      fs << "}";
    }
    fs << "cameras"
       << "[";
    for (const Camera& cam : rig.cameras) {
      cv::Mat K(3, 3, CV_64F), dist(1, 5, CV_64F), R(3, 3, CV_64F), t(3, 1, CV_64F);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          K.at<double>(i, j) = cam.K(i, j);
          R.at<double>(i, j) = cam.cam_from_world.rotation(i, j);
        }
        t.at<double>(i) = cam.cam_from_world.translation(i);
      }
      for (int i = 0; i < 5; ++i) dist.at<double>(i) = cam.dist[i];
      fs << "{"
         << "name" << cam.name << "width" << cam.width << "height" << cam.height << "K" << K
         << "dist" << dist << "R" << R << "t" << t << "}";
    }
    fs << "]";
    fs.release();
  }
  out.commit();
}

}  // namespace voxcap

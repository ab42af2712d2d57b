#include "voxcap/io/rig_io.h"

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <yaml-cpp/yaml.h>

#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"

namespace voxcap {
namespace {

// Reads one camera's keys, with `where` ("cameras[1] (C2)") in every message.
class CameraReader {
 public:
  CameraReader(const std::string& path, const cv::FileNode& node, const std::string& where)
      : path_(path), node_(node), where_(where) {}

  Error error(const std::string& what) const { return fileError(path_, where_ + ": " + what); }

  cv::FileNode require(const char* key) const {
    cv::FileNode n = node_[key];
    if (n.empty() || n.isNone()) throw error(std::string("missing key '") + key + "'");
    return n;
  }

  double number(const char* key) const {
    cv::FileNode n = require(key);
    if (!n.isReal() && !n.isInt()) throw error(std::string("key '") + key + "' must be a number");
    const double v = static_cast<double>(n);
    if (!std::isfinite(v)) throw error(std::string("key '") + key + "' is not finite");
    return v;
  }

  // A matrix of the given total shape; `alt_rows/alt_cols` allow a transposed vector.
  cv::Mat matrix(const char* key, int rows, int cols, bool allow_transpose = false) const {
    cv::FileNode n = require(key);
    cv::Mat m;
    if (n.isMap()) {
      // Check the declared shape before OpenCV allocates it (a corrupt "rows: 2000000000" would).
      const cv::FileNode r = n["rows"], c = n["cols"];
      const double nr = r.isInt() || r.isReal() ? static_cast<double>(r) : -1, nc = c.isInt() || c.isReal() ? static_cast<double>(c) : -1;
      const bool fits = (nr == rows && nc == cols) || (allow_transpose && nr == cols && nc == rows);
      if (!fits)
        throw error(std::string("key '") + key + "' must be " + std::to_string(rows) + "x" + std::to_string(cols) +
                    ", got " + (nr >= 0 && nr < 1e6 ? std::to_string(static_cast<long>(nr)) : std::string("?")) + "x" +
                    (nc >= 0 && nc < 1e6 ? std::to_string(static_cast<long>(nc)) : std::string("?")));
    }
    try {
      n >> m;
    } catch (const cv::Exception&) {
      m.release();
    }
    if (m.empty()) {
      // Also accept a plain YAML sequence of numbers.
      if (n.isSeq()) {
        std::vector<double> values;
        for (const auto& item : n) {
          if (!item.isReal() && !item.isInt()) throw error(std::string("key '") + key + "' has a non-number entry");
          values.push_back(static_cast<double>(item));
        }
        if (static_cast<int>(values.size()) == rows * cols) m = cv::Mat(values, true).reshape(1, rows);
        else
          throw error(std::string("key '") + key + "' must have " + std::to_string(rows * cols) +
                      " values, got " + std::to_string(values.size()));
      } else {
        throw error(std::string("key '") + key + "' is not a matrix (expected !!opencv-matrix)");
      }
    }
    const bool ok = (m.rows == rows && m.cols == cols) || (allow_transpose && m.rows == cols && m.cols == rows);
    if (!ok || m.channels() != 1)
      throw error(std::string("key '") + key + "' must be " + std::to_string(rows) + "x" + std::to_string(cols) +
                  ", got " + std::to_string(m.rows) + "x" + std::to_string(m.cols));
    m.convertTo(m, CV_64F);
    for (int i = 0; i < m.rows; ++i)
      for (int j = 0; j < m.cols; ++j)
        if (!std::isfinite(m.at<double>(i, j))) throw error(std::string("key '") + key + "' contains NaN or Inf");
    return m.reshape(1, rows);
  }

 private:
  std::string path_;
  cv::FileNode node_;
  std::string where_;
};

Eigen::Vector3d readVector3(const std::string& path, const cv::FileNode& node, const std::string& where) {
  cv::Mat m;
  if (node.isSeq()) {
    std::vector<double> v;
    for (const auto& item : node) v.push_back(static_cast<double>(item));
    if (v.size() != 3) throw fileError(path, where + " must have 3 values");
    return {v[0], v[1], v[2]};
  }
  try {
    node >> m;
  } catch (const cv::Exception&) {
  }
  if (m.total() != 3) throw fileError(path, where + " must be a 3-vector");
  m.convertTo(m, CV_64F);
  return {m.at<double>(0), m.at<double>(1), m.at<double>(2)};
}

Camera readCamera(const std::string& path, const cv::FileNode& node, int index) {
  std::string where = "cameras[" + std::to_string(index) + "]";
  if (!node.isMap()) throw fileError(path, where + ": must be a map of camera keys");
  cv::FileNode name_node = node["name"];
  if (name_node.empty() || !name_node.isString()) throw fileError(path, where + ": missing key 'name'");
  Camera cam;
  cam.name = static_cast<std::string>(name_node);
  where += " (" + cam.name + ")";
  CameraReader r(path, node, where);

  const double w = r.number("width"), h = r.number("height");
  if (w < 1 || h < 1 || w != std::floor(w) || h != std::floor(h))
    throw r.error("width and height must be positive integers");
  cam.width = static_cast<int>(w);
  cam.height = static_cast<int>(h);

  const cv::Mat K = r.matrix("K", 3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) cam.K(i, j) = K.at<double>(i, j);
  if (cam.K(0, 0) <= 0 || cam.K(1, 1) <= 0) throw r.error("K must have positive focal lengths");
  if (cam.K(1, 0) != 0 || cam.K(2, 0) != 0 || cam.K(2, 1) != 0 || cam.K(2, 2) != 1)
    throw r.error("K must be upper triangular with K(2,2) = 1");

  const cv::Mat dist = r.matrix("dist", 1, 5, true);
  for (int i = 0; i < 5; ++i) cam.dist[i] = dist.at<double>(i);

  const cv::Mat R = r.matrix("R", 3, 3);
  const cv::Mat t = r.matrix("t", 3, 1, true);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) cam.cam_from_world.rotation(i, j) = R.at<double>(i, j);
    cam.cam_from_world.translation(i) = t.at<double>(i);
  }
  const Eigen::Matrix3d& Rm = cam.cam_from_world.rotation;
  const double ortho = (Rm.transpose() * Rm - Eigen::Matrix3d::Identity()).norm();
  if (ortho > 1e-6) throw r.error("R is not orthonormal (|R^T R - I| = " + std::to_string(ortho) + ")");
  if (Rm.determinant() < 0) throw r.error("R is a reflection (det R = -1), not a rotation");
  return cam;
}

}  // namespace

namespace {
// Lines before the text yaml-cpp sees, plus one for 1-based line numbers.
int yamlLineOffset(const std::string& text) { return text.rfind("%YAML:", 0) == 0 ? 2 : 1; }
}  // namespace

Rig readRig(const std::string& path) {
  if (!std::filesystem::exists(path)) throw fileError(path, "file not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fileError(path, "cannot be read");
  return parseRig(std::string(std::istreambuf_iterator<char>(in), {}), path);
}

namespace {

Rig parseRigText(const std::string& text, const std::string& path) {
  cv::FileStorage fs;
  try {
    if (!fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML))
      throw fileError(path, "cannot be opened as YAML");
  } catch (const cv::Exception& e) {
    throw fileError(path, std::string("not valid OpenCV YAML: ") + e.msg);
  }
  const cv::FileNode root = fs.root();
  if (!root.isMap()) throw fileError(path, "a rig.yaml is a map of keys (format, fps, cameras, ...)");
  const cv::FileNode format = root["format"];
  if (format.empty()) throw fileError(path, std::string("missing key 'format' (expected \"") + kDatasetFormat + "\")");
  if (!format.isString() || static_cast<std::string>(format) != kDatasetFormat)
    throw fileError(path, std::string("format must be \"") + kDatasetFormat + "\"");

  Rig rig;
  CameraReader top(path, root, "top level");
  rig.fps = top.number("fps");
  if (rig.fps <= 0) throw fileError(path, "fps must be positive");
  const cv::FileNode fc = root["frame_count"];
  if (!fc.empty()) {
    const double n = static_cast<double>(fc);
    if (!fc.isInt() || n < 0) throw fileError(path, "frame_count must be a non-negative integer");
    rig.frame_count = static_cast<int>(n);
  }
  const cv::FileNode cams = root["cameras"];
  if (cams.empty()) throw fileError(path, "missing key 'cameras'");
  if (!cams.isSeq() || cams.size() == 0) throw fileError(path, "'cameras' must be a non-empty list");
  int index = 0;
  for (const auto& node : cams) {
    Camera cam = readCamera(path, node, index++);
    if (rig.cameraIndex(cam.name) >= 0) throw fileError(path, "camera name '" + cam.name + "' appears twice");
    rig.cameras.push_back(std::move(cam));
  }
  const cv::FileNode volume = root["volume"];
  if (!volume.empty()) {
    if (volume["min"].empty() || volume["max"].empty()) throw fileError(path, "volume needs keys 'min' and 'max'");
    Box3d box;
    box.min = readVector3(path, volume["min"], "volume.min");
    box.max = readVector3(path, volume["max"], "volume.max");
    if (!box.min.allFinite() || !box.max.allFinite() || !box.valid())
      throw fileError(path, "volume.max must be greater than volume.min on every axis");
    rig.volume = box;
    // Every camera must look at the volume: a camera with the volume behind it has R or t wrong
    // (often cam_from_world given as world_from_cam).
    const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
    for (const Camera& cam : rig.cameras)
      if (cam.toCamera(centre).z() <= 0)
        throw fileError(path, "camera '" + cam.name + "': the capture volume is behind it (its centre has z <= 0 "
                              "in camera coordinates); R and t must map world to camera, x_cam = R x_world + t");
  }
  const cv::FileNode height = root["subject_height"];
  if (!height.empty()) {
    const double h = static_cast<double>(height);
    if (!(h > 0.5 && h < 3.0)) throw fileError(path, "subject_height must be in metres (0.5 .. 3)");
    rig.subject_height = h;
  }
  return rig;
}

}  // namespace

Rig parseRig(const std::string& text, const std::string& path) {
  // yaml-cpp checks the syntax first: OpenCV 4.6's YAML reader can loop forever or fail inside the
  // standard library on malformed text (found by scripts/fuzz.sh), yaml-cpp reports a line.
  try {
    const std::size_t eol = text.find('\n');
    const bool opencv_header = text.rfind("%YAML:", 0) == 0;
    const YAML::Node doc = YAML::Load(opencv_header ? (eol == std::string::npos ? "" : text.substr(eol + 1)) : text);
    if (!doc.IsMap()) throw fileError(path, "a rig.yaml is a map of keys (format, fps, cameras, ...)");
  } catch (const YAML::Exception& e) {
    throw fileError(path, "not valid YAML (line " + std::to_string(e.mark.line + (yamlLineOffset(text))) + "): " + e.msg);
  }
  try {
    return parseRigText(text, path);
  } catch (const Error&) {
    throw;
  } catch (const cv::Exception& e) {
    // OpenCV asserts on a document of the wrong shape (a list where a map should be, ...).
    throw fileError(path, std::string("not a valid rig.yaml (") + e.err + ")");
  } catch (const std::exception& e) {
    // OpenCV's YAML reader can fail inside the standard library on garbage input.
    throw fileError(path, std::string("not a valid rig.yaml (the YAML reader failed: ") + e.what() + ")");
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
      fs << "volume" << "{";
      fs << "min" << "[" << rig.volume->min.x() << rig.volume->min.y() << rig.volume->min.z() << "]";
      fs << "max" << "[" << rig.volume->max.x() << rig.volume->max.y() << rig.volume->max.z() << "]";
      fs << "}";
    }
    fs << "cameras" << "[";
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
      fs << "{" << "name" << cam.name << "width" << cam.width << "height" << cam.height << "K" << K
         << "dist" << dist << "R" << R << "t" << t << "}";
    }
    fs << "]";
    fs.release();
  }
  out.commit();
}

}  // namespace voxcap

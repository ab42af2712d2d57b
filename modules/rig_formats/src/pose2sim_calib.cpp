#include "voxcap/rig_formats/pose2sim_calib.h"

#include <Eigen/Geometry>
#include <cmath>

#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"
#include "format_support.h"
#include "voxcap/rig_formats/toml_subset.h"

namespace voxcap {
namespace {

// Reads one camera table, naming the file, the table and the key in every error.
class TableReader {
 public:
  TableReader(const std::string& path, const TomlTable& table) : path_(path), table_(table) {}

  [[noreturn]] void fail(const std::string& problem, int line) const {
    throw fileError(path_ + ":" + std::to_string(line), "[" + table_.name + "]: " + problem);
  }

  const TomlValue& require(const char* key) const {
    const TomlValue* v = table_.find(key);
    if (!v) fail(std::string("missing key '") + key + "'", table_.line);
    return *v;
  }

  double number(const TomlValue& v, const std::string& what) const {
    if (v.kind != TomlValue::Kind::kNumber) fail(what + " must be a number", v.line);
    if (!std::isfinite(v.number)) fail(what + " is not finite", v.line);
    return v.number;
  }

  // A flat list of numbers of one of the allowed lengths.
  std::vector<double> numbers(const char* key, std::initializer_list<size_t> lengths) const {
    const TomlValue& v = require(key);
    if (v.kind != TomlValue::Kind::kArray)
      fail(std::string("'") + key + "' must be an array", v.line);
    bool fits = false;
    for (size_t n : lengths) fits = fits || v.items.size() == n;
    if (!fits)
      fail(std::string("'") + key + "' has " + std::to_string(v.items.size()) +
               " values, expected " + formatSupport::listOf(lengths),
           v.line);
    std::vector<double> out;
    for (size_t i = 0; i < v.items.size(); ++i)
      out.push_back(number(v.items[i], std::string("'") + key + "'[" + std::to_string(i) + "]"));
    return out;
  }

  Eigen::Matrix3d matrix3(const char* key) const {
    const TomlValue& v = require(key);
    if (v.kind != TomlValue::Kind::kArray || v.items.size() != 3)
      fail(std::string("'") + key + "' must be 3 rows of 3 numbers", v.line);
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
      const TomlValue& row = v.items[r];
      if (row.kind != TomlValue::Kind::kArray || row.items.size() != 3)
        fail(std::string("'") + key + "' must be 3 rows of 3 numbers", row.line);
      for (int c = 0; c < 3; ++c)
        m(r, c) = number(row.items[c], std::string("'") + key + "'[" + std::to_string(r) + "][" +
                                           std::to_string(c) + "]");
    }
    return m;
  }

 private:
  const std::string& path_;
  const TomlTable& table_;
};

Camera cameraFromTable(const std::string& path, const TomlTable& table) {
  const TableReader read(path, table);
  Camera cam;
  const TomlValue* name = table.find("name");
  if (name && name->kind != TomlValue::Kind::kString)
    read.fail("'name' must be a string", name->line);
  cam.name = name ? name->text : table.name;
  if (const TomlValue* fisheye = table.find("fisheye")) {
    if (fisheye->kind != TomlValue::Kind::kBool)
      read.fail("'fisheye' must be true or false", fisheye->line);
    if (fisheye->boolean)
      read.fail(
          "fisheye cameras (cv2.fisheye's model) are not supported; voxcap's model is "
          "OpenCV's pinhole with [k1 k2 p1 p2 k3]",
          fisheye->line);
  }
  const std::vector<double> size = read.numbers("size", {2});
  cam.width = static_cast<int>(std::lround(size[0]));
  cam.height = static_cast<int>(std::lround(size[1]));
  if (cam.width <= 0 || cam.height <= 0 || cam.width != size[0] || cam.height != size[1])
    read.fail("'size' must be two positive whole numbers [width, height]",
              read.require("size").line);
  cam.K = read.matrix3("matrix");
  const std::vector<double> d = read.numbers("distortions", {4, 5});
  for (size_t i = 0; i < d.size(); ++i) cam.dist[i] = d[i];
  const std::vector<double> r = read.numbers("rotation", {3});
  const std::vector<double> t = read.numbers("translation", {3});
  cam.cam_from_world.rotation =
      formatSupport::rotationFromRodrigues(Eigen::Vector3d(r[0], r[1], r[2]));
  cam.cam_from_world.translation = Eigen::Vector3d(t[0], t[1], t[2]);
  formatSupport::checkCamera(cam, path + ": [" + table.name + "]");
  return cam;
}

}  // namespace

Rig parsePose2SimCalib(const std::string& text, const std::string& path) {
  std::vector<TomlTable> tables;
  try {
    tables = parseToml(text, path);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + " (not TOML; a Pose2Sim Calib.toml was expected)");
  }
  Rig rig;
  for (const TomlTable& table : tables) {
    if (table.name.empty()) {
      if (!table.entries.empty())
        throw fileError(
            path + ":" + std::to_string(table.entries.front().second.line),
            "key '" + table.entries.front().first + "' lies outside any [camera] table");
      continue;
    }
    if (table.name == "metadata") continue;
    rig.cameras.push_back(cameraFromTable(path, table));
  }
  if (rig.cameras.empty()) throw fileError(path, "no camera tables ([cam_01], ...) in the file");
  formatSupport::checkUniqueNames(rig, path);
  return rig;
}

Rig readPose2SimCalib(const std::string& path) {
  return parsePose2SimCalib(formatSupport::readText(path), path);
}

std::string formatPose2SimCalib(const Rig& rig) {
  std::string out;
  auto list = [](std::initializer_list<double> v) {
    std::string s = "[ ";
    bool first = true;
    for (double x : v) {
      s += (first ? "" : ", ") + tomlNumber(x);
      first = false;
    }
    return s + "]";
  };
  for (const Camera& cam : rig.cameras) {
    const Eigen::Matrix3d& K = cam.K;
    const Eigen::Vector3d r = formatSupport::rodriguesFromRotation(cam.cam_from_world.rotation);
    const Eigen::Vector3d& t = cam.cam_from_world.translation;
    const auto& d = cam.dist;
    out += "[" + cam.name + "]\n";
    out += "name = " + tomlString(cam.name) + "\n";
    out += "size = " + list({double(cam.width), double(cam.height)}) + "\n";
    out += "matrix = [ " + list({K(0, 0), K(0, 1), K(0, 2)}) + ", " +
           list({K(1, 0), K(1, 1), K(1, 2)}) + ", " + list({K(2, 0), K(2, 1), K(2, 2)}) + "]\n";
    out += "distortions = " +
           (d[4] == 0 ? list({d[0], d[1], d[2], d[3]}) : list({d[0], d[1], d[2], d[3], d[4]})) +
           "\n";
    out += "rotation = " + list({r.x(), r.y(), r.z()}) + "\n";
    out += "translation = " + list({t.x(), t.y(), t.z()}) + "\n";
    out += "fisheye = false\n\n";
  }
  out += "[metadata]\nadjusted = false\nerror = 0.0\n";
  return out;
}

void writePose2SimCalib(const std::string& path, const Rig& rig) {
  writeTextFile(path, formatPose2SimCalib(rig));
}

}  // namespace voxcap

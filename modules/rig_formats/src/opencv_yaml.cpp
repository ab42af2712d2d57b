#include "opencv_yaml.h"

#include <cmath>

#include "format_support.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/io/yaml_text.h"

namespace voxcap::opencvYaml {
namespace {

bool toNumber(const YAML::Node& n, double* out) {
  if (!n || !n.IsScalar()) return false;
  const std::string& text = n.Scalar();
  char* end = nullptr;
  *out = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size();
}

}  // namespace

YAML::Node load(const std::string& path) {
  std::string text = formatSupport::readText(path);
  int dropped = 0;
  if (text.rfind("%YAML", 0) == 0) {
    const std::size_t eol = text.find('\n');
    text = eol == std::string::npos ? "" : text.substr(eol + 1);
    dropped = 1;
  }
  const YAML::Node root = parseYamlText(text, path, 1 + dropped);
  if (!root.IsMap()) throw fileError(path, "not an OpenCV FileStorage file (a map of keys)");
  return root;
}

std::vector<double> matrix(const YAML::Node& map, const std::string& key, int rows, int cols,
                           const std::string& path) {
  const YAML::Node n = map[key];
  if (!n || n.IsNull()) throw fileError(path, "missing key '" + key + "'");
  YAML::Node data = n;
  double r = rows, c = cols;
  if (n.IsMap()) {
    if (!toNumber(n["rows"], &r) || !toNumber(n["cols"], &c))
      throw fileError(path, "key '" + key + "' needs 'rows' and 'cols' (an !!opencv-matrix)");
    data = n["data"];
  }
  const bool vector = rows == 1 || cols == 1;
  const bool fits = (r == rows && c == cols) || (vector && r == cols && c == rows);
  if (!fits)
    throw fileError(path, "key '" + key + "' must be " + std::to_string(rows) + "x" +
                              std::to_string(cols) + ", got " + std::to_string(int(r)) + "x" +
                              std::to_string(int(c)));
  if (!data || !data.IsSequence()) throw fileError(path, "key '" + key + "' has no matrix data");
  std::vector<double> values;
  for (const YAML::Node& item : data) {
    double v = 0;
    if (!toNumber(item, &v)) throw fileError(path, "key '" + key + "' has a non-number entry");
    if (!std::isfinite(v)) throw fileError(path, "key '" + key + "' contains NaN or Inf");
    values.push_back(v);
  }
  if (static_cast<int>(values.size()) != rows * cols)
    throw fileError(path, "key '" + key + "' must have " + std::to_string(rows * cols) +
                              " values, got " + std::to_string(values.size()));
  return values;
}

std::vector<double> vector(const YAML::Node& map, const std::string& key,
                           std::initializer_list<int> lengths, const std::string& path) {
  const YAML::Node n = map[key];
  if (!n || n.IsNull()) throw fileError(path, "missing key '" + key + "'");
  const YAML::Node data = n.IsMap() ? n["data"] : n;
  const int size = data && data.IsSequence() ? static_cast<int>(data.size()) : -1;
  for (int length : lengths)
    if (size == length) return matrix(map, key, 1, length, path);
  std::string valid;
  for (int length : lengths) valid += (valid.empty() ? "" : " or ") + std::to_string(length);
  throw fileError(path, "key '" + key + "' must hold " + valid + " values");
}

std::vector<std::string> names(const YAML::Node& map, const std::string& key,
                               const std::string& path) {
  const YAML::Node n = map[key];
  if (!n || n.IsNull()) throw fileError(path, "missing key '" + key + "'");
  if (!n.IsSequence() || n.size() == 0)
    throw fileError(path, "key '" + key + "' must be a non-empty list of camera names");
  std::vector<std::string> out;
  for (const YAML::Node& item : n) {
    if (!item.IsScalar() || item.Scalar().empty())
      throw fileError(path, "key '" + key + "' has an entry that is not a name");
    out.push_back(item.Scalar());
  }
  return out;
}

double number(const YAML::Node& map, const std::string& key, const std::string& path,
              double fallback) {
  const YAML::Node n = map[key];
  if (!n || n.IsNull()) return fallback;
  double v = 0;
  if (!toNumber(n, &v) || !std::isfinite(v))
    throw fileError(path, "key '" + key + "' must be a number");
  return v;
}

std::string firstKey(const YAML::Node& map, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (map[k] && !map[k].IsNull()) return k;
  return "";
}

Eigen::Matrix3d matrix3(const std::vector<double>& v) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = v[3 * i + j];
  return m;
}

void write(const std::string& path, const std::function<void(cv::FileStorage&)>& body) {
  AtomicFile out(path);
  {
    cv::FileStorage fs(out.tempPath(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw fileError(out.path(), "cannot be written");
    body(fs);
  }
  out.commit();
}

}  // namespace voxcap::opencvYaml

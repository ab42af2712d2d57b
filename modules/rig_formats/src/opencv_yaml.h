#pragma once
// Reading OpenCV FileStorage YAML (what cv::FileStorage and EasyMocap write) with yaml-cpp, with
// the file and key named in every error; writing it with cv::FileStorage, so that OpenCV reads
// what we write.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <functional>
#include <opencv2/core/persistence.hpp>
#include <string>
#include <vector>

namespace voxcap::opencvYaml {

// The document of a FileStorage YAML file (its "%YAML:1.0" line dropped); throws voxcap::Error
// naming the file for text that is not YAML.
YAML::Node load(const std::string& path);

// Node `key` of `map` as a rows x cols matrix (an !!opencv-matrix or a plain list of numbers; a
// vector either way round), row-major. Throws naming the file and the key.
std::vector<double> matrix(const YAML::Node& map, const std::string& key, int rows, int cols,
                           const std::string& path);
// Node `key` as a vector (1 x n or n x 1) whose length is one of `lengths`.
std::vector<double> vector(const YAML::Node& map, const std::string& key,
                           std::initializer_list<int> lengths, const std::string& path);
// `key` as a list of strings (FileStorage writes names that look like numbers as numbers).
std::vector<std::string> names(const YAML::Node& map, const std::string& key,
                               const std::string& path);
// `key` as a number, or `fallback` when absent.
double number(const YAML::Node& map, const std::string& key, const std::string& path,
              double fallback);
// The first of `keys` that `map` has, or "" when it has none.
std::string firstKey(const YAML::Node& map, std::initializer_list<const char*> keys);

Eigen::Matrix3d matrix3(const std::vector<double>& row_major);

// Writes `path` atomically as FileStorage YAML, `body` giving its keys; throws naming the file when
// it cannot be written.
void write(const std::string& path, const std::function<void(cv::FileStorage&)>& body);

}  // namespace voxcap::opencvYaml

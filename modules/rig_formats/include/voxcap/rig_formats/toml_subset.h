#pragma once
// The part of TOML (toml.io, v1.0) that calibration files use: [table] headers, `key = value`
// lines, and values that are basic strings, numbers, booleans or arrays of them (nested, spread
// over lines). Inline tables, dates, literal and multi-line strings and dotted keys are refused
// with the file and line named. Keys keep their file order, as the cameras of a rig must.

#include <string>
#include <utility>
#include <vector>

namespace voxcap {

struct TomlValue {
  enum class Kind { kString, kNumber, kBool, kArray };
  Kind kind = Kind::kNumber;
  std::string text;  // kString
  double number = 0;
  bool boolean = false;
  std::vector<TomlValue> items;  // kArray
  int line = 0;                  // where the value starts, for messages
};

struct TomlTable {
  std::string name;  // "" for the keys before the first header
  int line = 0;
  std::vector<std::pair<std::string, TomlValue>> entries;

  const TomlValue* find(const std::string& key) const;
};

// Throws voxcap::Error "<path>:<line>: <problem>" on text outside the subset or a repeated key.
std::vector<TomlTable> parseToml(const std::string& text, const std::string& path);

// Writing: a number with enough digits to read back the same double, and a string quoted.
std::string tomlNumber(double v);
std::string tomlString(const std::string& s);

}  // namespace voxcap

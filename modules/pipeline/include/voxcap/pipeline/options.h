#pragma once
// Declared options of a stage (PDAL style): name, help text, default, bound to a member. Values
// come from the pipeline file or `--<stage>.<option>=value` overrides as text and are parsed here,
// so an unknown option or a bad value is reported with the stage, the option and the valid choices.

#include <functional>
#include <string>
#include <vector>

namespace voxcap {

struct OptionInfo {
  std::string name;
  std::string help;
  std::string type;           // "number", "integer", "bool", "text"
  std::string default_value;  // as text
  std::string value;          // current, as text
};

class Options {
 public:
  explicit Options(std::string owner = "") : owner_(std::move(owner)) {}
  void setOwner(std::string owner) { owner_ = std::move(owner); }

  void add(const std::string& name, const std::string& help, double* target, double default_value);
  void add(const std::string& name, const std::string& help, int* target, int default_value);
  void add(const std::string& name, const std::string& help, bool* target, bool default_value);
  void add(const std::string& name, const std::string& help, std::string* target,
           std::string default_value);

  bool has(const std::string& name) const;
  // Parses `value` into the option; throws voxcap::Error for an unknown name (listing the valid
  // ones) or a value that is not of the option's type.
  void set(const std::string& name, const std::string& value);
  std::vector<OptionInfo> list() const;
  std::string names() const;  // "a, b, c"

 private:
  struct Entry {
    OptionInfo info;
    std::function<void(const std::string&)> parse;  // throws std::invalid_argument on bad text
    std::function<std::string()> current;
  };
  const Entry* find(const std::string& name) const;
  std::string owner_;
  std::vector<Entry> entries_;
};

}  // namespace voxcap

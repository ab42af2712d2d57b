#pragma once
// Stages by name ("carve.sfs"), each with a one-line description. Registration is explicit
// (registerBuiltinStages in pipelines/runner), so nothing depends on static initialisation order.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "voxcap/pipeline/stage.h"

namespace voxcap {

class StageRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Stage>()>;
  struct Entry {
    std::string type;
    std::string description;
    Factory factory;
  };

  void add(const std::string& type, const std::string& description, Factory factory);
  template <typename StageT>
  void add(const std::string& type, const std::string& description) {
    add(type, description, [] { return std::unique_ptr<Stage>(new StageT()); });
  }

  bool has(const std::string& type) const;
  // Builds a stage with its options declared; throws voxcap::Error listing the known stages.
  std::unique_ptr<Stage> create(const std::string& type) const;
  const std::vector<Entry>& entries() const { return entries_; }
  std::string names() const;

 private:
  std::vector<Entry> entries_;
};

}  // namespace voxcap

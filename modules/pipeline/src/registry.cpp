#include "voxcap/pipeline/registry.h"

#include "voxcap/core/error.h"

namespace voxcap {

void StageRegistry::add(const std::string& type, const std::string& description, Factory factory) {
  if (has(type)) throw Error("stage '" + type + "' registered twice");
  entries_.push_back({type, description, std::move(factory)});
}

bool StageRegistry::has(const std::string& type) const {
  for (const Entry& e : entries_)
    if (e.type == type) return true;
  return false;
}

std::string StageRegistry::names() const {
  std::string s;
  for (const Entry& e : entries_) s += (s.empty() ? "" : ", ") + e.type;
  return s;
}

std::unique_ptr<Stage> StageRegistry::create(const std::string& type) const {
  for (const Entry& e : entries_) {
    if (e.type != type) continue;
    std::unique_ptr<Stage> stage = e.factory();
    stage->type_ = type;
    stage->options_.setOwner(type);
    stage->declareOptions(stage->options_);
    return stage;
  }
  throw Error("unknown stage '" + type + "'; known stages: " + names());
}

}  // namespace voxcap

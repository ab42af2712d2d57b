#include "voxcap/pipeline/pipeline.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/io/yaml_text.h"

namespace fs = std::filesystem;

namespace voxcap {

Override parseOverride(const std::string& arg) {
  std::string s = arg;
  if (s.rfind("--", 0) == 0) s = s.substr(2);
  const auto eq = s.find('=');
  const auto dot = s.substr(0, eq).rfind('.');
  if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 >= eq)
    throw Error("override '" + arg +
                "' must look like --<stage>.<option>=<value>, e.g. --carve.sfs.voxel_size=0.01");
  return {s.substr(0, dot), s.substr(dot + 1, eq - dot - 1), s.substr(eq + 1)};
}

namespace {

// `dump` is an option of every step, parsed like a stage's bool options.
void setDump(PipelineStep& step, const std::string& value) {
  Options dump_option(step.stage->type());
  dump_option.add("dump", "", &step.dump, step.dump);
  dump_option.set("dump", value);
}

}  // namespace

Pipeline Pipeline::load(const std::string& path, const StageRegistry& registry,
                        const std::vector<Override>& overrides) {
  Pipeline p =
      parse(readTextFile(path, "pipeline file not found or unreadable"), path, registry, overrides);
  p.dir_ = fs::path(path).parent_path().string();
  return p;
}

Pipeline Pipeline::parse(const std::string& text, const std::string& name,
                         const StageRegistry& registry, const std::vector<Override>& overrides) {
  Pipeline p;
  p.name_ = name;
  const YAML::Node root = parseYamlText(text, name);
  if (!root || root.IsNull())
    throw fileError(name, "empty pipeline: expected a list of stages like '- type: carve.sfs'");
  if (!root.IsSequence())
    throw fileError(name, "a pipeline is a YAML list of stages ('- type: <stage>'), got a " +
                              std::string(root.IsMap() ? "map" : "single value"));
  for (const YAML::Node& item : root) {
    const int line = item.Mark().line + 1;
    const std::string where = name + ":" + std::to_string(line);
    if (!item.IsMap()) throw Error(where + ": each stage must be a map with a 'type' key");
    const YAML::Node type = item["type"];
    if (!type || !type.IsScalar())
      throw Error(where + ": stage has no 'type' (known stages: " + registry.names() + ")");
    PipelineStep step;
    step.line = line;
    try {
      step.stage = registry.create(type.as<std::string>());
    } catch (const Error& e) {
      throw Error(where + ": " + e.what());
    }
    for (const auto& kv : item) {
      if (!kv.first.IsScalar())
        throw Error(where + ": stage '" + step.stage->type() +
                    "': an option name must be a single word");
      const std::string key = kv.first.as<std::string>();
      if (key == "type") continue;
      if (!kv.second.IsScalar())
        throw Error(where + ": stage '" + step.stage->type() + "': option '" + key +
                    "' must be a single value");
      const std::string value = kv.second.as<std::string>();
      try {
        if (key == "dump") {
          setDump(step, value);
        } else if (!step.stage->options().has(key)) {
          throw Error("stage '" + step.stage->type() + "': unknown option '" + key +
                      "'; valid options: " + step.stage->options().names() + ", dump");
        } else {
          step.stage->options().set(key, value);
        }
      } catch (const Error& e) {
        throw Error(where + ": " + e.what());
      }
    }
    p.steps_.push_back(std::move(step));
  }

  for (const Override& o : overrides) {
    bool applied = false;
    for (PipelineStep& step : p.steps_) {
      if (step.stage->type() != o.stage) continue;
      applied = true;
      if (o.option == "dump") {
        setDump(step, o.value);
      } else if (!step.stage->options().has(o.option)) {
        throw Error("override --" + o.stage + "." + o.option + ": stage '" + o.stage +
                    "' has no option '" + o.option +
                    "'; valid options: " + step.stage->options().names() + ", dump");
      } else {
        step.stage->options().set(o.option, o.value);
      }
    }
    if (!applied) {
      std::string in_pipeline;
      for (const PipelineStep& s : p.steps_)
        in_pipeline += (in_pipeline.empty() ? "" : ", ") + s.stage->type();
      throw Error("override --" + o.stage + "." + o.option + ": no stage '" + o.stage + "' in " +
                  name + " (its stages: " + in_pipeline + ")");
    }
  }

  // Typed graph check: the dataset gives a frame set; each stage takes what the previous gives, and
  // every payload it reads beside its input was given by an earlier stage.
  PayloadType previous = PayloadType::FrameSet;
  std::string previous_name = "the dataset reader";
  std::set<PayloadType> given = {PayloadType::FrameSet};
  for (const PipelineStep& step : p.steps_) {
    const std::string where =
        name + ":" + std::to_string(step.line) + ": stage '" + step.stage->type() + "'";
    if (step.stage->inputType() != previous)
      throw Error(where + " takes a " + payloadTypeName(step.stage->inputType()) + " but " +
                  previous_name + " gives a " + payloadTypeName(previous));
    for (const PayloadType t : step.stage->reads())
      if (!given.count(t))
        throw Error(where + " reads the frame's " + payloadTypeName(t) +
                    ", which no stage before it gives" +
                    (t == PayloadType::SilhouetteSet
                         ? " (add silhouette.load or silhouette.extract before it)"
                         : ""));
    previous = step.stage->outputType();
    given.insert(previous);
    previous_name = "stage '" + step.stage->type() + "'";
  }
  // Option values out of range, named here so that `voxcap validate` refuses what `run` would.
  for (const PipelineStep& step : p.steps_) {
    try {
      step.stage->validate();
    } catch (const Error& e) {
      throw Error(name + ":" + std::to_string(step.line) + ": " + e.what());
    }
  }
  return p;
}

PayloadType Pipeline::outputType() const {
  return steps_.empty() ? PayloadType::FrameSet : steps_.back().stage->outputType();
}

void Pipeline::initialize(const StageContext& given) {
  StageContext context = given;
  if (context.pipeline_dir.empty()) context.pipeline_dir = dir_;
  // Every stage's options and sizes first, so a bad value is named before any stage does work.
  for (PipelineStep& step : steps_) {
    try {
      step.stage->validate();
      step.stage->checkFits(context);
    } catch (const Error& e) {
      throw Error(name_ + ":" + std::to_string(step.line) + ": " + e.what());
    }
  }
  for (PipelineStep& step : steps_) {
    try {
      step.stage->initialize(context);
    } catch (const Error& e) {
      throw Error(name_ + ":" + std::to_string(step.line) + ": " + e.what());
    }
  }
}

std::string Pipeline::describe() const {
  std::string s;
  for (const PipelineStep& step : steps_) {
    s += step.stage->type();
    for (const OptionInfo& o : step.stage->options().list()) s += " " + o.name + "=" + o.value;
    if (step.dump) s += " dump=true";
    s += "\n";
  }
  return s;
}

}  // namespace voxcap

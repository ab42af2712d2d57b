#pragma once
// A pipeline file (YAML) is an ordered list of stages:
//
//     - type: silhouette.load
//     - type: carve.sfs
//       voxel_size: 0.02
//       dump: true
//
// Loading builds every stage, sets its options, applies command-line overrides
// (`--<stage>.<option>=value`, as in PDAL) and checks that each stage takes what the previous one
// gives, all before a frame is read. Every error names the file, the line and the stage.

#include <memory>
#include <string>
#include <vector>

#include "voxcap/pipeline/registry.h"

namespace voxcap {

struct Override {
  std::string stage;   // stage type, e.g. "carve.sfs"
  std::string option;  // e.g. "voxel_size"
  std::string value;
};

// "--carve.sfs.voxel_size=0.01" -> {carve.sfs, voxel_size, 0.01}; throws voxcap::Error if
// malformed.
Override parseOverride(const std::string& arg);

struct PipelineStep {
  std::unique_ptr<Stage> stage;
  bool dump = false;
  int line = 0;  // in the pipeline file, 1-based
};

class Pipeline {
 public:
  // The first stage takes a frame set (what the dataset reader gives).
  static Pipeline load(const std::string& path, const StageRegistry& registry,
                       const std::vector<Override>& overrides = {});
  static Pipeline parse(const std::string& text, const std::string& name,
                        const StageRegistry& registry, const std::vector<Override>& overrides = {});

  const std::string& name() const { return name_; }
  std::vector<PipelineStep>& steps() { return steps_; }
  const std::vector<PipelineStep>& steps() const { return steps_; }
  PayloadType outputType() const;
  // Checks options and prepares every stage for the rig (throws on the first bad one). A context
  // without a pipeline_dir gets the folder of the file load() read.
  void initialize(const StageContext& context);
  // A text listing of the stages with their option values, for logs and run.json.
  std::string describe() const;

 private:
  std::string name_;
  std::string dir_;  // the file's folder (load), else empty
  std::vector<PipelineStep> steps_;
};

}  // namespace voxcap

#pragma once
// An output written once the frames are done, registered beside the stages (PDAL's writers are the
// model): the pose files and the stage-time plot are sinks, so the runner knows no file format
// beyond the dataset's own joints.csv. `voxcap run` passes the built-in ones (builtin_stages.h).

#include <memory>
#include <string>
#include <vector>

#include "voxcap/pipeline/run_summary.h"

namespace voxcap {

class RunSink {
 public:
  virtual ~RunSink() = default;
  // The file it writes in the output folder, e.g. "poses.bvh".
  virtual std::string file() const = 0;
  // Whether the run gives it something to write (the pose files: a pipeline that ends in a pose).
  virtual bool wants(const RunSummary& summary) const { return true; }
  // Writes `path` from the finished run; throws on failure (the runner reports it, the run is
  // kept).
  virtual void write(const std::string& path, const RunSummary& summary) const = 0;
};

using RunSinks = std::vector<std::shared_ptr<const RunSink>>;

}  // namespace voxcap

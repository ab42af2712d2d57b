#pragma once
// Runs a manifest's takes, each as its own `voxcap run` process (so a take that crashes takes
// nothing else with it), up to `jobs` at once. Each take writes into <out>/takes/<name>/: the
// run's outputs, log.txt (its stdout and stderr) and take.json (state, exit code, error). A take
// that fails is recorded and the others go on. With `resume`, finished takes are skipped and the
// others continue with `voxcap run --resume` from their last complete frame. Children are ended
// when the batch process dies, so a killed batch leaves no take running.

#include <string>
#include <vector>

#include "voxcap/batch/batch_summary.h"
#include "voxcap/batch/manifest.h"

namespace voxcap {

struct BatchOptions {
  std::string out_dir;
  int jobs = 1;
  bool resume = false;
  std::string voxcap;         // the voxcap binary that runs each take
  std::vector<int> only;      // indices of the takes to run; empty: all
  bool progress = true;       // per-take and overall progress on stderr
  bool write_summary = true;  // batch.csv and batch.html at the end
};

// The arguments of one take's `voxcap run` (without the binary).
std::vector<std::string> takeArguments(const Take& take, const std::string& out_dir, bool resume);

// Runs the takes; returns the summary of every take in the manifest (also those not selected).
BatchSummary runBatch(const Manifest& manifest, const BatchOptions& options);

}  // namespace voxcap

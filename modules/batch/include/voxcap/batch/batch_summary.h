#pragma once
// The summary of a batch, from what its takes left on disk: <out>/batch.csv (one row per take:
// name, state, exit code, frames, frames with a pose, fps, Eq. (7) mean and median when the
// dataset has truth, error, report) and <out>/batch.html (the same table, each take linked to its
// report.html). Written at the end of `voxcap batch`, or alone (`--summary`, the Slurm array's
// last step).

#include <string>
#include <vector>

#include "voxcap/batch/manifest.h"
#include "voxcap/batch/take_record.h"

namespace voxcap {

struct BatchSummary {
  std::vector<TakeRecord> records;  // in the manifest's order
  int ok = 0, failed = 0, unfinished = 0;
};

BatchSummary summariseBatch(const Manifest& manifest, const std::string& out_dir);
// Writes batch.csv and batch.html; returns the summary they show.
BatchSummary writeBatchSummary(const Manifest& manifest, const std::string& out_dir);

}  // namespace voxcap

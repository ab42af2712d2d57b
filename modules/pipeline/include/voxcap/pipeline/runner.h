#pragma once
// Drives the frames of a dataset through a pipeline: times every stage, writes the dumps, streams
// the pose output to <out>/joints.csv (one row per frame, empty cells where no pose) and finishes
// with <out>/run.json and the outputs of the run's sinks (run_sink.h). A frame that fails in a
// stage is logged, counted and skipped; the run goes on.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "voxcap/io/dataset.h"
#include "voxcap/pipeline/pipeline.h"
#include "voxcap/pipeline/run_sink.h"
#include "voxcap/pipeline/run_summary.h"
#include "voxcap/pipeline/stage.h"

namespace voxcap {

struct RunOptions {
  std::string out_dir;
  int first_frame = 0;
  int end_frame = -1;  // exclusive; -1: the dataset's frame count
  bool progress = true;
  // Continue an interrupted run in out_dir from its last complete frame (same pipeline, options,
  // dataset and frame range), giving the same outputs as an uninterrupted run.
  bool resume = false;
  // Outputs written once the frames are done (run_sink.h); `voxcap run` passes the built-in ones.
  RunSinks sinks;
  // Called after each frame with what its stages gave (also for a frame that failed part-way),
  // e.g. to keep the voxels for the report's 3D view. An observer that throws is logged.
  std::vector<std::function<void(int frame, const FrameContext& context)>> frame_observers;
};

// "A:B" -> [A, B) ; "A:" -> [A, end); throws voxcap::Error if malformed.
void parseFrameRange(const std::string& text, int& first, int& end);

RunSummary runPipeline(Pipeline& pipeline, const std::shared_ptr<Dataset>& dataset,
                       const RunOptions& options);

}  // namespace voxcap

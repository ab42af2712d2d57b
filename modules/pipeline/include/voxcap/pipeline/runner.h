#pragma once
// Drives the frames of a dataset through a pipeline: times every stage, writes the dumps, streams the
// pose output to <out>/joints.csv (one row per frame, empty cells where no pose) and finishes with
// <out>/run.json, and the poses exported as poses.bvh, poses.trc and poses.json. A frame that fails in a stage is logged, counted and skipped; the run goes on.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "voxcap/exports/pose_track.h"
#include "voxcap/io/dataset.h"
#include "voxcap/pipeline/pipeline.h"

namespace voxcap {

struct RunOptions {
  std::string out_dir;
  int first_frame = 0;
  int end_frame = -1;  // exclusive; -1: the dataset's frame count
  bool progress = true;
  // Continue an interrupted run in out_dir from its last complete frame (same pipeline, options,
  // dataset and frame range), giving the same outputs as an uninterrupted run.
  bool resume = false;
};

struct StageStats {
  std::string type;
  int frames_processed = 0;
  int frames_failed = 0;
  double total_ms = 0.0;
  double max_ms = 0.0;
  double meanMs() const { return frames_processed ? total_ms / frames_processed : 0.0; }
};

struct RunSummary {
  int frames_total = 0;            // frames processed by this call (after a resume: the rest)
  int resumed_from = -1;           // the first frame this call processed after --resume, else -1
  int frames_ok = 0;
  int frames_failed = 0;
  int camera_frames_missing = 0;  // (camera, frame) silhouettes the dataset lacked or could not read
  double wall_seconds = 0.0;
  double fps = 0.0;               // end to end, frames_total / wall_seconds
  std::vector<StageStats> stages;
  std::vector<std::string> failures;  // "frame 12: stage carve.sfs: ..."
  std::string joints_csv;             // path, empty if the pipeline gives no pose
  std::vector<std::string> exports;   // poses.bvh, poses.trc, poses.json (when there is a pose)
  PoseTrack poses;                    // every frame's pose, fitness and model (pose pipelines)
  std::string run_json;
  std::string stage_plot;             // stage_ms.png: mean ms per frame of every stage
};

// "A:B" -> [A, B) ; "A:" -> [A, end); throws voxcap::Error if malformed.
void parseFrameRange(const std::string& text, int& first, int& end);

RunSummary runPipeline(Pipeline& pipeline, const std::shared_ptr<Dataset>& dataset, const RunOptions& options);

}  // namespace voxcap

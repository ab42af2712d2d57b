#pragma once
// What a run did: frames, per-stage timings, failures, and where its outputs went.

#include <string>
#include <vector>

#include "voxcap/io/pose_track.h"

namespace voxcap {

struct StageStats {
  std::string type;
  int frames_processed = 0;
  int frames_failed = 0;
  double total_ms = 0.0;
  double max_ms = 0.0;
  double meanMs() const { return frames_processed ? total_ms / frames_processed : 0.0; }
};

struct RunSummary {
  int frames_total = 0;   // frames processed by this call (after a resume: the rest)
  int resumed_from = -1;  // the first frame this call processed after --resume, else -1
  int frames_ok = 0;
  int frames_failed = 0;
  int camera_frames_missing =
      0;  // (camera, frame) silhouettes the dataset lacked or could not read
  double wall_seconds = 0.0;
  double fps = 0.0;  // end to end, frames_total / wall_seconds
  std::vector<StageStats> stages;
  std::vector<std::string> failures;  // "frame 12: stage carve.sfs: ..."
  std::string joints_csv;             // path, empty if the pipeline gives no pose
  PoseTrack poses;                    // every frame's pose, fitness and model (pose pipelines)
  std::string run_json;
  std::vector<std::string> outputs;  // the files the run's sinks wrote (run_sink.h)
};

}  // namespace voxcap

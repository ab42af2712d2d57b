#pragma once
// What `voxcap run` does after the frames: Eq. (7) against the dataset's truth when it has one
// (<out>/eval/), overlays (a few frames for the report, or every frame and a video per camera), and
// <out>/report.html with its 3D view (viewer_page.h).

#include <optional>
#include <string>
#include <vector>

#include "voxcap/eval/pose_error.h"
#include "voxcap/pipeline/runner.h"
#include "voxcap/report/hull_recorder.h"
#include "voxcap/report/overlays.h"

namespace voxcap {

struct FinishOptions {
  std::string pipeline_file;
  std::vector<std::string> overrides;
  bool all_overlays = false;  // every frame as PNG, and a video per camera
  int report_frames = 4;      // overlay frames shown in the report
  // The voxels the report's 3D view shows (HullRecorder::hulls()); none: the skeletons alone.
  const std::vector<FrameHull>* hulls = nullptr;
};

struct FinishedRun {
  std::optional<EvalResult> eval;
  std::string eval_dir;
  OverlayOutputs overlays;
  std::string report;
  std::string viewer_error;  // why the report has no 3D view; empty when it has one
};

// Never throws for a failed step: each is logged and left out, the rest goes on.
FinishedRun finishRun(const Dataset& dataset, const RunSummary& summary, const std::string& out_dir,
                      const FinishOptions& options);

}  // namespace voxcap

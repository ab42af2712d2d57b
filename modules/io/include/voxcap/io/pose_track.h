#pragma once
// A tracked sequence: one record per frame, in frame order, as a run records it (for --resume) and
// its pose files take it.

#include <optional>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/skeleton.h"

namespace voxcap {

struct PoseRecord {
  int frame = 0;
  Skeleton pose;                   // empty when the frame has no pose
  double fitness = 0.0;            // the tracker's fraction of voxels explained (0 when unknown)
  bool reinitialised = false;      // the frame was (re)initialised rather than tracked
  std::optional<BodyModel> model;  // the subject's fitted model, when the pipeline gives one
};

struct PoseTrack {
  double fps = 60.0;
  std::vector<PoseRecord> frames;
};

}  // namespace voxcap

#pragma once
// The pose files a run ends with, as run sinks (pipeline/run_sink.h): poses.bvh, poses.trc and
// poses.json, each written from the run's poses when the pipeline ends in a pose.

#include "voxcap/pipeline/run_sink.h"

namespace voxcap {

RunSinks poseFileSinks();

}  // namespace voxcap

#pragma once
// Every stage voxcap ships, registered by name, and the run sinks `voxcap run` ends with. A new
// stage or sink is one line in builtin_stages.cpp.

#include "voxcap/pipeline/registry.h"
#include "voxcap/pipeline/run_sink.h"

namespace voxcap {

const StageRegistry& builtinStages();
// poses.bvh, poses.trc, poses.json (exports/pose_sinks.h) and stage_ms.png (report/stage_plot.h).
RunSinks builtinSinks();

}  // namespace voxcap

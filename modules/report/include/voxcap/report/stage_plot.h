#pragma once
// stage_ms.png, the mean milliseconds per frame of every stage (run.json's figures), as a run sink
// (pipeline/run_sink.h).

#include <memory>

#include "voxcap/pipeline/run_sink.h"

namespace voxcap {

std::shared_ptr<const RunSink> stagePlotSink();

}  // namespace voxcap

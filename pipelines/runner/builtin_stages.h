#pragma once
// Every stage voxcap ships, registered by name. A new stage is one line in builtin_stages.cpp.

#include "voxcap/pipeline/registry.h"

namespace voxcap {

const StageRegistry& builtinStages();

}  // namespace voxcap

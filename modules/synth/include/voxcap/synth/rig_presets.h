#pragma once
// Camera rigs for synthetic captures:
//   he4   - 4 cameras like HumanEva-II: 656x490 at 60 Hz at the corners of a ~3 x 3 m area
//   ring8 - 8 cameras on a ring at two heights
//   tri3  - 3 cameras 120 degrees apart
// Every second camera has lens distortion. Each rig carries a capture volume for carving.

#include <string>
#include <vector>

#include "voxcap/core/camera.h"

namespace voxcap {

const std::vector<std::string>& rigPresetNames();
// A preset by name, or a rig.yaml path; throws voxcap::Error naming the presets.
Rig rigPreset(const std::string& name_or_file);

}  // namespace voxcap

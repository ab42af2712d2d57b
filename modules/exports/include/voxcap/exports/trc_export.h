#pragma once
// OpenSim's marker format (.trc): the 15 joints as markers, millimetres, Y up (OpenSim's
// convention: (x, y, z)_world -> (x, z, -y)_file), tab-separated; frames without a pose, or joints
// not available, have empty cells.

#include <string>

#include "voxcap/io/pose_track.h"

namespace voxcap {

std::string trcText(const PoseTrack& track, const std::string& file_name);
void writeTrc(const std::string& path, const PoseTrack& track);  // atomic

}  // namespace voxcap

#pragma once
// poses.json: per frame the joints (metres, voxcap's world, Z up; null when not available), the
// tracker's fitness and whether the frame was re-initialised.
//   {"fps": 60, "units": "m", "up": "z", "joints": [...names...],
//    "frames": [{"frame": 0, "time_s": 0.0, "fitness": 0.93, "reinitialised": true,
//                "joints": {"head": [x, y, z] | null, ...}}, ...]}

#include <string>

#include "voxcap/io/pose_track.h"

namespace voxcap {

std::string posesJsonText(const PoseTrack& track);
void writePosesJson(const std::string& path, const PoseTrack& track);  // atomic
// Reads poses.json back; throws voxcap::Error naming the file and the problem.
PoseTrack readPosesJson(const std::string& path);

}  // namespace voxcap

#pragma once
// `voxcap calibrate synth`: a calibration session (session.h's layout) rendered from a known rig,
// the ground truth of the calibration tests and a way to try the tools without cameras.

#include <string>

#include "voxcap/calib/board.h"
#include "voxcap/core/camera.h"

namespace voxcap {

// Renders a session of `rig` (intrinsics views per camera, the floor view with the board's first
// corner at the world origin, and shared views between neighbouring cameras) into `dir`.
void writeSyntheticSession(const Rig& rig, const BoardSpec& spec, const std::string& dir,
                           int views_per_camera = 30, unsigned seed = 1, int shared_views = 6);

}  // namespace voxcap

#pragma once
// Pose2Sim's (and Anipose's) Calib.toml: one [table] per camera with `name`, `size` [w, h],
// `matrix` (K, 3x3), `distortions` [k1 k2 p1 p2] (Anipose adds k3), `rotation` (a Rodrigues
// vector) and `translation` (metres), world to camera as cv2.projectPoints takes them, and
// `fisheye`. A [metadata] table is skipped. The pixel convention is OpenCV's, as voxcap's.

#include <string>

#include "voxcap/core/camera.h"

namespace voxcap {

// The cameras of the file, in its order; fps and frame_count are left at the Rig's defaults (the
// format has neither). Throws voxcap::Error naming the file, the line and the key.
Rig parsePose2SimCalib(const std::string& text, const std::string& path);
Rig readPose2SimCalib(const std::string& path);

// The file's text. Four distortion terms when k3 is zero (as Pose2Sim writes), five otherwise.
std::string formatPose2SimCalib(const Rig& rig);
void writePose2SimCalib(const std::string& path, const Rig& rig);

}  // namespace voxcap

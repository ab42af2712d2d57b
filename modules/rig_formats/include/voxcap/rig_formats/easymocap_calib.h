#pragma once
// EasyMocap's calibration: a folder with `intri.yml` (`names`, and per camera `K_<name>` 3x3 and
// `dist_<name>` 1x5 or 1x4, OpenCV's order) and `extri.yml` (`names`, and per camera `Rot_<name>`
// 3x3 and `R_<name>` its Rodrigues vector, `T_<name>` 3x1 in metres, world to camera:
// x_cam = Rot x_world + T), both OpenCV FileStorage YAML. The format has no image size: reading
// takes it with the principal point at the image's centre, as EasyMocap's own converters do.

#include <string>

#include "voxcap/core/camera.h"

namespace voxcap {

// Throws voxcap::Error naming the file and the key.
Rig readEasyMocapCalib(const std::string& folder);
// Writes intri.yml and extri.yml into `folder` (created if needed).
void writeEasyMocapCalib(const std::string& folder, const Rig& rig);

}  // namespace voxcap

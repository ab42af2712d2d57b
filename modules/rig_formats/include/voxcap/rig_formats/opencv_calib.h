#pragma once
// One OpenCV FileStorage YAML file per camera in a folder (`<camera>.yml`), as OpenCV's
// calibration sample writes a camera (`camera_matrix`, `distortion_coefficients`, `image_width`,
// `image_height`) plus the camera's pose in the world, `R` (3x3, or a 3x1 Rodrigues vector) and
// `T` (3x1, metres), world to camera: x_cam = R x_world + T, as cv::calibrateCamera's and
// cv::solvePnP's rvec and tvec give it for a board that defines the world. Also read: `K`,
// `cameraMatrix`, `dist`, `D`, `distCoeffs`, `rvec`, `t`, `tvec`, `width`, `height`. Without a
// size, the principal point is taken to be the image's centre. Files are read in name order.

#include <string>

#include "voxcap/core/camera.h"

namespace voxcap {

Rig readOpenCvCalib(const std::string& folder);
void writeOpenCvCalib(const std::string& folder, const Rig& rig);

}  // namespace voxcap

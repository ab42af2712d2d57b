#pragma once
// HumanEva's calibration: a folder of `<camera>.cal` files, one per camera (the Bouguet model,
// world to camera in millimetres; importers/humaneva.h reads one). The format has no image size:
// reading takes the principal point as the image's centre unless the caller sets the size.

#include <string>

#include "voxcap/core/camera.h"

namespace voxcap {

Rig readHumanEvaCalib(const std::string& folder);
// One <camera>.cal per camera: fc cc alpha_c kc R T, as the toolkit's fscanf reads them.
void writeHumanEvaCalib(const std::string& folder, const Rig& rig);

}  // namespace voxcap

#pragma once
// rig.yaml of the dataset spec (../shared/spec/dataset-format.md), read and written with
// cv::FileStorage. Reading validates everything and throws voxcap::Error naming the file, the
// camera and the key: missing keys, wrong matrix shapes, NaNs, non-rotation R, non-positive sizes.

#include <string>

#include "voxcap/core/camera.h"

namespace voxcap {

constexpr const char* kDatasetFormat = "voxcap-dataset-1";

Rig readRig(const std::string& path);
// The same from text (`path` names it in messages).
Rig parseRig(const std::string& text, const std::string& path);
// Written to a temporary name and renamed, so a reader never sees half a file.
void writeRig(const std::string& path, const Rig& rig);

}  // namespace voxcap

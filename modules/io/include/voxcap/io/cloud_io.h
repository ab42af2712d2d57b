#pragma once
// PCD files of labelled voxel clouds (binary, with the `label` and `voxel_class` fields).

#include <string>

#include "voxcap/core/voxel_point.h"

namespace voxcap {

void savePcd(const std::string& path, const LabelledCloud& cloud);  // atomic, binary
LabelledCloud loadPcd(const std::string& path);                     // throws voxcap::Error

}  // namespace voxcap

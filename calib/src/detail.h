#pragma once
// Small helpers shared by the calibration sources (private to calib).

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "voxcap/core/camera.h"
#include "voxcap/core/error.h"

namespace voxcap::calib_detail {

// a_from_c = a_from_b * b_from_c.
inline Rigid3d compose(const Rigid3d& a_from_b, const Rigid3d& b_from_c) {
  return {a_from_b.rotation * b_from_c.rotation, a_from_b.rotation * b_from_c.translation + a_from_b.translation};
}

// Writes an image, making its folder; throws voxcap::Error naming the file when it cannot.
inline void writeImage(const std::filesystem::path& path, const cv::Mat& img) {
  std::filesystem::create_directories(path.parent_path());
  if (!cv::imwrite(path.string(), img)) throw fileError(path.string(), "cannot be written");
}

}  // namespace voxcap::calib_detail

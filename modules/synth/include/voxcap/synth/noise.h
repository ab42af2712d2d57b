#pragma once
// Silhouette noise presets (seeded):
//   clean - the rendered masks as they are
//   noisy - random erosion or dilation, jittered boundary, small false blobs and holes
//   hard  - noisy, plus a missing limb chunk in one camera, a shadow blob at the feet and about 1%
//   of
//           camera frames dropped
// Colour frames (--images) get their own noise for noisy and hard: sensor noise, a global gain
// flicker and a soft cast shadow on the floor around the feet (the body's pixels untouched by it).

#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

namespace voxcap {

enum class NoisePreset { Clean, Noisy, Hard };
NoisePreset parseNoisePreset(const std::string& name);  // throws voxcap::Error naming the presets

// Where the body is in this camera, for the noise that follows body parts.
struct NoiseHints {
  std::vector<cv::Point2f> limb_points;  // projections of elbows, wrists, knees
  std::vector<cv::Point2f> feet;         // projections of the floor under the ankles
  float scale_px = 40.0f;                // about the image size of a 10 cm body part
};

// Applies the preset to one camera's mask in place; returns false when this camera frame is
// dropped. `chunk_camera`: whether this camera is the one that loses a limb chunk (hard).
bool applyNoise(NoisePreset preset, cv::Mat& mask, const NoiseHints& hints, bool chunk_camera,
                std::mt19937& rng);

// Applies the preset to one camera's colour frame (CV_8UC3) in place; `body`: the rendered mask
// before any mask noise (the shadow falls on the background only).
void applyImageNoise(NoisePreset preset, cv::Mat& image, const cv::Mat& body,
                     const NoiseHints& hints, std::mt19937& rng);

}  // namespace voxcap

#include "voxcap/silhouette/camera_gate.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <opencv2/core.hpp>

#include "voxcap/core/error.h"

namespace voxcap {

void CameraGate::declareOptions(Options& options) {
  options.add("min_cameras", "fail the frame when fewer cameras than this have a silhouette",
              &min_cameras_, 1);
  options.add("dark_fraction",
              "leave out a camera whose mask has under this fraction of the median foreground of "
              "the cameras "
              "that see the subject (a camera gone dark); 0: never",
              &fraction_, 0.05);
}

std::optional<std::pair<std::string, std::string>> CameraGate::problem() const {
  if (min_cameras_ < 1)
    return std::make_pair(std::string("min_cameras"), std::string("must be at least 1"));
  if (!(fraction_ >= 0 && fraction_ < 1))
    return std::make_pair(std::string("dark_fraction"), std::string("must be in [0, 1)"));
  return std::nullopt;
}

void CameraGate::prepare(const Rig& rig, std::string stage) {
  names_.clear();
  for (const Camera& cam : rig.cameras) names_.push_back(cam.name);
  stage_ = std::move(stage);
  dark_.clear();
}

void CameraGate::apply(SilhouetteSet& set) {
  if (fraction_ > 0) {
    dark_.resize(set.masks.size(), false);
    std::vector<int> counts(set.masks.size(), -1);
    std::vector<int> seen;
    for (std::size_t c = 0; c < set.masks.size(); ++c) {
      if (set.masks[c].empty()) continue;
      counts[c] = cv::countNonZero(set.masks[c]);
      if (counts[c] > 0) seen.push_back(counts[c]);
    }
    if (seen.size() >= 3) {  // a dark camera needs at least two others that see the subject
      std::nth_element(seen.begin(), seen.begin() + seen.size() / 2, seen.end());
      const double limit = fraction_ * seen[seen.size() / 2];
      for (std::size_t c = 0; c < set.masks.size(); ++c) {
        if (counts[c] < 0) continue;
        const bool dark = counts[c] < limit;
        if (dark != dark_[c])
          spdlog::warn("{}: frame {}: camera {} {}", stage_, set.frame,
                       c < names_.size() ? names_[c] : std::to_string(c + 1),
                       dark ? "has gone dark (next to no foreground while the others see the "
                              "subject); left out until it recovers"
                            : "sees the subject again");
        dark_[c] = dark;
        if (dark) set.masks[c].release();
      }
    }
  }
  if (set.available() < min_cameras_)
    throw Error("only " + std::to_string(set.available()) + " of " +
                std::to_string(set.masks.size()) +
                " cameras have a silhouette (min_cameras = " + std::to_string(min_cameras_) + ")");
}

}  // namespace voxcap

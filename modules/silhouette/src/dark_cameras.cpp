#include "voxcap/silhouette/dark_cameras.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <opencv2/core.hpp>

namespace voxcap {

void DarkCameraFilter::reset(double fraction, std::vector<std::string> names, std::string stage) {
  fraction_ = fraction;
  names_ = std::move(names);
  stage_ = std::move(stage);
  dark_.clear();
}

void DarkCameraFilter::apply(SilhouetteSet& set) {
  if (fraction_ <= 0) return;
  dark_.resize(set.masks.size(), false);
  std::vector<int> counts(set.masks.size(), -1);
  std::vector<int> seen;
  for (std::size_t c = 0; c < set.masks.size(); ++c) {
    if (set.masks[c].empty()) continue;
    counts[c] = cv::countNonZero(set.masks[c]);
    if (counts[c] > 0) seen.push_back(counts[c]);
  }
  if (seen.size() < 3) return;  // a dark camera needs at least two others that see the subject
  std::nth_element(seen.begin(), seen.begin() + seen.size() / 2, seen.end());
  const double limit = fraction_ * seen[seen.size() / 2];
  for (std::size_t c = 0; c < set.masks.size(); ++c) {
    if (counts[c] < 0) continue;
    const bool dark = counts[c] < limit;
    if (dark != dark_[c])
      spdlog::warn("{}: frame {}: camera {} {}", stage_, set.frame, c < names_.size() ? names_[c] : std::to_string(c + 1),
                   dark ? "has gone dark (next to no foreground while the others see the subject); left out until it recovers"
                        : "sees the subject again");
    dark_[c] = dark;
    if (dark) set.masks[c].release();
  }
}

}  // namespace voxcap

#include "voxcap/silhouette/load_stage.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "voxcap/core/error.h"

namespace voxcap {

void SilhouetteLoadStage::declareOptions(Options& options) {
  options.add("threshold", "mask pixels above this value are the person (0..254)", &threshold_, 0);
  options.add("min_cameras", "fail the frame when fewer cameras than this have a silhouette", &min_cameras_, 1);
  options.add("dark_fraction",
              "leave out a camera whose mask has under this fraction of the median foreground of the cameras "
              "that see the subject (a camera gone dark); 0: never",
              &dark_fraction_, 0.05);
}

void SilhouetteLoadStage::checkOptions() const {
  if (threshold_ < 0 || threshold_ > 254) throw optionError("threshold", "must be in 0..254");
  if (min_cameras_ < 1) throw optionError("min_cameras", "must be at least 1");
  if (!(dark_fraction_ >= 0 && dark_fraction_ < 1)) throw optionError("dark_fraction", "must be in [0, 1)");
}

void SilhouetteLoadStage::prepare(const StageContext& context) {
  names_.clear();
  for (const Camera& cam : context.rig.cameras) names_.push_back(cam.name);
  dark_.clear();
}

void SilhouetteLoadStage::leaveOutDarkCameras(SilhouetteSet& set) {
  if (dark_fraction_ <= 0) return;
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
  const double limit = dark_fraction_ * seen[seen.size() / 2];
  for (std::size_t c = 0; c < set.masks.size(); ++c) {
    if (counts[c] < 0) continue;
    const bool dark = counts[c] < limit;
    if (dark != dark_[c])
      spdlog::warn("silhouette.load: frame {}: camera {} {}", set.frame, c < names_.size() ? names_[c] : std::to_string(c + 1),
                   dark ? "has gone dark (next to no foreground while the others see the subject); left out until it recovers"
                        : "sees the subject again");
    dark_[c] = dark;
    if (dark) set.masks[c].release();
  }
}

Payload SilhouetteLoadStage::run(const Payload& input, FrameContext&) {
  const FrameSet& frames = std::get<FrameSet>(input);
  SilhouetteSet out;
  out.frame = frames.frame();
  out.masks.resize(frames.cameraCount());
  for (int c = 0; c < frames.cameraCount(); ++c) {
    const cv::Mat& s = frames.silhouette(c);
    if (!s.empty()) cv::threshold(s, out.masks[c], threshold_, 255, cv::THRESH_BINARY);
  }
  leaveOutDarkCameras(out);
  if (out.available() < min_cameras_)
    throw Error("only " + std::to_string(out.available()) + " of " + std::to_string(frames.cameraCount()) +
                " cameras have a silhouette (min_cameras = " + std::to_string(min_cameras_) + ")");
  return out;
}

}  // namespace voxcap

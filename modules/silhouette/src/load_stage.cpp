#include "voxcap/silhouette/load_stage.h"

#include <opencv2/imgproc.hpp>

#include "voxcap/core/error.h"

namespace voxcap {

void SilhouetteLoadStage::declareOptions(Options& options) {
  options.add("threshold", "mask pixels above this value are the person (0..254)", &threshold_, 0);
  options.add("min_cameras", "fail the frame when fewer cameras than this have a silhouette", &min_cameras_, 1);
}

void SilhouetteLoadStage::checkOptions() const {
  if (threshold_ < 0 || threshold_ > 254) throw optionError("threshold", "must be in 0..254");
  if (min_cameras_ < 1) throw optionError("min_cameras", "must be at least 1");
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
  if (out.available() < min_cameras_)
    throw Error("only " + std::to_string(out.available()) + " of " + std::to_string(frames.cameraCount()) +
                " cameras have a silhouette (min_cameras = " + std::to_string(min_cameras_) + ")");
  return out;
}

}  // namespace voxcap

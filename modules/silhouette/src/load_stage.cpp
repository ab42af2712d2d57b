#include "voxcap/silhouette/load_stage.h"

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
  std::vector<std::string> names;
  for (const Camera& cam : context.rig.cameras) names.push_back(cam.name);
  dark_cameras_.reset(dark_fraction_, names, "silhouette.load");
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
  dark_cameras_.apply(out);
  if (out.available() < min_cameras_)
    throw Error("only " + std::to_string(out.available()) + " of " + std::to_string(frames.cameraCount()) +
                " cameras have a silhouette (min_cameras = " + std::to_string(min_cameras_) + ")");
  return out;
}

}  // namespace voxcap

#include "voxcap/silhouette/load_stage.h"

#include <opencv2/imgproc.hpp>

#include "voxcap/core/error.h"
#include "voxcap/core/parallel.h"

namespace voxcap {

void SilhouetteLoadStage::declareOptions(Options& options) {
  options.add("threshold", "mask pixels above this value are the person (0..254)", &threshold_, 0);
  cameras_.declareOptions(options);
}

void SilhouetteLoadStage::checkOptions() const {
  if (threshold_ < 0 || threshold_ > 254) throw optionError("threshold", "must be in 0..254");
  if (const auto p = cameras_.problem()) throw optionError(p->first, p->second);
}

void SilhouetteLoadStage::prepare(const StageContext& context) {
  cameras_.prepare(context.rig, "silhouette.load");
}

void SilhouetteLoadStage::prefetchInput(const FrameSet& frames) const {
  for (int c = 0; c < frames.cameraCount(); ++c) frames.silhouette(c);
}

Payload SilhouetteLoadStage::run(const Payload& input, FrameContext&) {
  const FrameSet& frames = std::get<FrameSet>(input);
  SilhouetteSet out;
  out.frame = frames.frame();
  out.masks.resize(frames.cameraCount());
  // Each camera's PNG decoded on its own thread (--threads): the cameras' slots are independent.
  parallelFor(frames.cameraCount(), [&](int c) {
    const cv::Mat& s = frames.silhouette(c);
    if (!s.empty()) cv::threshold(s, out.masks[c], threshold_, 255, cv::THRESH_BINARY);
  });
  cameras_.apply(out);
  return out;
}

}  // namespace voxcap

#include "voxcap/silhouette/extractor.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/background_segm.hpp>

#include "voxcap/core/error.h"
#include "voxcap/io/frame_source.h"

namespace voxcap {

ExtractMethod parseExtractMethod(const std::string& name) {
  if (name == "static") return ExtractMethod::Static;
  if (name == "mog2") return ExtractMethod::Mog2;
  if (name == "knn") return ExtractMethod::Knn;
  throw Error("unknown silhouette method '" + name + "' (valid: static, mog2, knn)");
}

namespace {

cv::Mat bgrOrThrow(const cv::Mat& frame) {
  cv::Mat bgr = asBgr(frame);
  if (bgr.empty()) throw Error("silhouette extraction needs 8-bit colour or grey frames");
  return bgr;
}

}  // namespace

SilhouetteExtractor::SilhouetteExtractor(const ExtractorOptions& options, const cv::Mat& background)
    : options_(options) {
  if (!background.empty()) background_ = bgrOrThrow(background).clone();
  switch (options_.method) {
    case ExtractMethod::Static:
      if (background_.empty()) throw Error("the static silhouette model needs a background image");
      return;
    case ExtractMethod::Mog2:
      adaptive_ = cv::createBackgroundSubtractorMOG2(options_.history, 16.0,
                                                     options_.foreground.suppress_shadows);
      break;
    case ExtractMethod::Knn:
      adaptive_ = cv::createBackgroundSubtractorKNN(options_.history, 400.0,
                                                    options_.foreground.suppress_shadows);
      break;
  }
  if (!background_.empty()) {
    cv::Mat ignored;
    // Learnt from the image shown repeatedly. Not at learning rate 1: OpenCV 4.6's KNN then marks
    // every pixel foreground for ever.
    for (int i = 0; i < 20; ++i) adaptive_->apply(background_, ignored, 0.5);
    // From here on a steady rate: OpenCV's automatic one (1 / frames seen) would take the person
    // into the background within a few frames.
    learning_rate_ = 1.0 / options_.history;
  }
}

SilhouetteExtractor::~SilhouetteExtractor() = default;
SilhouetteExtractor::SilhouetteExtractor(SilhouetteExtractor&&) noexcept = default;
SilhouetteExtractor& SilhouetteExtractor::operator=(SilhouetteExtractor&&) noexcept = default;

cv::Mat SilhouetteExtractor::extract(const cv::Mat& frame) {
  cv::Mat mask = cleanMask(extractRaw(frame, nullptr), options_.cleanup);
  refineOutline(mask, frame);
  return mask;
}

void SilhouetteExtractor::refineOutline(cv::Mat& mask, const cv::Mat& frame,
                                        const cv::Mat& skip) const {
  if (!options_.chroma_half_resolution || adaptive_ || mask.empty()) return;
  dropColourOnlyOutline(mask, bgrOrThrow(frame), background_, options_.foreground.weakestLevel(),
                        skip);
}

cv::Mat SilhouetteExtractor::extractRaw(const cv::Mat& frame, cv::Mat* doubted,
                                        cv::Mat* shadows_out) {
  if (doubted) doubted->release();
  if (shadows_out) shadows_out->release();
  const cv::Mat bgr = bgrOrThrow(frame);
  cv::Mat raw;
  if (adaptive_) {
    adaptive_->apply(bgr, raw, learning_rate_);
    cv::threshold(raw, raw, 200, 255, cv::THRESH_BINARY);  // MOG2 / KNN mark shadows 127
  } else {
    if (bgr.size() != background_.size())
      throw Error("frame is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                  " but its background is " + std::to_string(background_.cols) + "x" +
                  std::to_string(background_.rows));
    cv::Mat shadows;
    raw = subtractBackground(bgr, background_, options_.foreground, &shadows, doubted);
    if (options_.background_rate > 0) {
      // Only where the frame shows the background: the person and shadows would be learnt.
      if (background_f_.empty()) background_.convertTo(background_f_, CV_32FC3);
      cv::accumulateWeighted(bgr, background_f_, options_.background_rate, (raw | shadows) == 0);
      background_f_.convertTo(background_, CV_8UC3);
    }
    if (shadows_out) *shadows_out = shadows;
  }
  return raw;
}

}  // namespace voxcap

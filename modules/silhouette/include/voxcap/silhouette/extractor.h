#pragma once
// One camera's silhouette extraction from colour frames: a static background model (background.h)
// or OpenCV's adaptive MOG2 / KNN models, then the clean-up of mask_cleanup.h.

#include <opencv2/core.hpp>
#include <memory>
#include <string>

#include "voxcap/silhouette/background.h"
#include "voxcap/silhouette/mask_cleanup.h"

namespace cv {
class BackgroundSubtractor;
}

namespace voxcap {

enum class ExtractMethod { Static, Mog2, Knn };
// "static", "mog2" or "knn"; throws voxcap::Error naming the valid ones.
ExtractMethod parseExtractMethod(const std::string& name);

struct ExtractorOptions {
  ExtractMethod method = ExtractMethod::Static;
  ForegroundOptions foreground;  // static model
  CleanupOptions cleanup;
  int history = 300;  // MOG2 / KNN: frames of history
  // Static model: each frame's background pixels (neither the person nor a shadow) move the
  // background this fraction of the way to the frame, so that it follows slowly drifting light.
  // 0: the background stays as given.
  double background_rate = 0.0;
  // Static model: drop the outline pixels that differ from the background by colour alone
  // (dropColourOnlyOutline, background.h), for frames whose colour is at half resolution.
  bool chroma_half_resolution = false;
};

class SilhouetteExtractor {
 public:
  // `background` (CV_8UC3, or grey): required for the static model; for MOG2 / KNN, when given, the
  // model starts from it instead of from the first frame.
  SilhouetteExtractor(const ExtractorOptions& options, const cv::Mat& background);
  ~SilhouetteExtractor();
  SilhouetteExtractor(SilhouetteExtractor&&) noexcept;
  SilhouetteExtractor& operator=(SilhouetteExtractor&&) noexcept;

  // The cleaned silhouette (CV_8UC1 0/255) of a frame (8-bit BGR, grey or BGRA) of this camera.
  // MOG2 / KNN learn from every frame given, so frames must come in order.
  cv::Mat extract(const cv::Mat& frame);
  // The same before the clean-up, and the pixels it doubts and all it calls shadow (background.h;
  // the static model only, else left empty).
  cv::Mat extractRaw(const cv::Mat& frame, cv::Mat* doubted, cv::Mat* shadows = nullptr);
  // With chroma_half_resolution and the static model, `mask` (of `frame`) without its outline
  // pixels that only colour tells from the background, but where `skip` is set.
  void refineOutline(cv::Mat& mask, const cv::Mat& frame, const cv::Mat& skip = cv::Mat()) const;
  const ExtractorOptions& options() const { return options_; }

 private:
  ExtractorOptions options_;
  cv::Mat background_;
  cv::Mat background_f_;  // the drifting background, kept in floating point (background_rate)
  cv::Ptr<cv::BackgroundSubtractor> adaptive_;
  double learning_rate_ = -1.0;  // OpenCV's automatic rate until a background image is given
};

}  // namespace voxcap

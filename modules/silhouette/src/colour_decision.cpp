#include "voxcap/silhouette/colour_decision.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace voxcap {
namespace {

// The neighbourhood segmented: the undecided region's box grown by this fraction of its size on
// every side, so that the background model sees what surrounds the subject.
constexpr double kContextFraction = 1.0 / 3.0;
// Around the subject (certain and undecided), a band of this fraction of the working image's
// longer side is only probably background: the subject's edge and any limb the background test
// lost there may be claimed by the subject's colours.
constexpr double kUnsureBandFraction = 0.03;

}  // namespace

cv::Mat decideByColour(const cv::Mat& image, const cv::Mat& certain, const cv::Mat& undecided,
                       const ColourDecisionOptions& options) {
  CV_Assert(image.type() == CV_8UC3 && certain.type() == CV_8UC1 && undecided.type() == CV_8UC1 &&
            certain.size() == image.size() && undecided.size() == image.size());
  cv::Mat out = cv::Mat::zeros(image.size(), CV_8UC1);
  if (cv::countNonZero(undecided) == 0) return out;
  cv::Rect box = cv::boundingRect(undecided);
  const int mx = static_cast<int>(std::ceil(kContextFraction * box.width));
  const int my = static_cast<int>(std::ceil(kContextFraction * box.height));
  box = cv::Rect(box.x - mx, box.y - my, box.width + 2 * mx, box.height + 2 * my) &
        cv::Rect(0, 0, image.cols, image.rows);
  const double scale =
      std::min(1.0, options.max_side_px / static_cast<double>(std::max(box.width, box.height)));
  cv::Mat colours, sure, open;
  cv::resize(image(box), colours, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::resize(certain(box), sure, colours.size(), 0, 0, cv::INTER_NEAREST);
  cv::resize(undecided(box), open, colours.size(), 0, 0, cv::INTER_NEAREST);

  cv::Mat labels(colours.size(), CV_8UC1, cv::Scalar(cv::GC_BGD));
  const int band = std::max(
      1, static_cast<int>(std::lround(kUnsureBandFraction * std::max(colours.cols, colours.rows))));
  cv::Mat near;
  cv::dilate(sure | open, near,
             cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * band + 1, 2 * band + 1)));
  labels.setTo(cv::GC_PR_BGD, near);
  labels.setTo(cv::GC_FGD, sure);
  labels.setTo(cv::GC_PR_FGD, open);
  const bool has_subject = cv::countNonZero(labels == cv::GC_FGD) > 0;
  const bool has_background = cv::countNonZero(labels == cv::GC_BGD) > 0;
  if (!has_subject || !has_background) return undecided.clone();

  cv::Mat background_model, subject_model;
  cv::grabCut(colours, labels, cv::Rect(), background_model, subject_model, options.iterations,
              cv::GC_INIT_WITH_MASK);
  cv::Mat subject = (labels == cv::GC_FGD) | (labels == cv::GC_PR_FGD);
  cv::resize(subject, subject, box.size(), 0, 0, cv::INTER_NEAREST);
  subject.copyTo(out(box));
  out &= undecided;
  return out;
}

}  // namespace voxcap

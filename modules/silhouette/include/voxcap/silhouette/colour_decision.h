#pragma once
// Pixels that no background can decide, decided by the frame's own colours (issue 28, item 4).
// Where a background estimate is undecided (no frame showed the pixel uncovered,
// background_estimate.h), the subject stands in every sample and the background's colour there is
// unknown. The frame still tells the subject's colours, from the pixels the background test is
// sure of, from the background's, from those around: a two-model colour segmentation with a
// smoothness term (GrabCut, cv::grabCut) labels the undecided pixels by which model they fit.

#include <opencv2/core.hpp>

namespace voxcap {

struct ColourDecisionOptions {
  // The segmentation runs on the undecided region's neighbourhood shrunk so that its longer side
  // has at most this many pixels: GrabCut's cost grows with the pixels, its answer hardly with
  // the resolution at a body's scale.
  int max_side_px = 320;
  int iterations = 2;  // GrabCut's rounds of model fit and cut
};

// `image`: the colour frame (CV_8UC3); `certain`: the pixels the background test calls the
// subject (CV_8UC1, non-zero), outside `undecided`; `undecided`: the pixels to decide. Returns the
// undecided pixels the colours give to the subject (CV_8UC1, 255). When the frame offers no
// sample of one of the two models near the undecided region, every undecided pixel is returned:
// without evidence the pixel stays the subject's, as the background estimate leaves it.
cv::Mat decideByColour(const cv::Mat& image, const cv::Mat& certain, const cv::Mat& undecided,
                       const ColourDecisionOptions& options = {});

}  // namespace voxcap

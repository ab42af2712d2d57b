#pragma once
// Turning a raw foreground into a silhouette: morphological opening (specks) and closing (cracks),
// only the largest connected components, and small holes filled. Holes that are large are kept:
// the gap between an arm and the torso is a real hole of the silhouette. The defaults are light:
// on `voxcap synth` frames a closing of 2 px and holes up to 1% filled glued arms to the torso
// (1.4% extra foreground) and doubled the tracking error; real footage may need more (options).

#include <opencv2/core.hpp>

namespace voxcap {

struct CleanupOptions {
  int open_radius_px = 1;   // 0: no opening
  int close_radius_px = 1;  // 0: no closing
  // Close before opening: fragments a pixel apart (a shirt the tests half took for the wall) join
  // and survive the opening, which still removes isolated specks.
  bool close_first = false;
  int max_components = 1;               // keep at most this many connected components (0: all)
  double min_component_fraction = 0.1;  // ...each at least this fraction of the largest
  double max_hole_fraction =
      0.001;  // fill holes smaller than this fraction of the foreground (0: none)
};

// CV_8UC1 in (>0 foreground), CV_8UC1 0/255 out.
cv::Mat cleanMask(const cv::Mat& raw, const CleanupOptions& options);

// The components of a clean `mask` (CV_8UC1, 0/255) that CleanupOptions::max_components and
// min_component_fraction would drop, taken out of `mask` and returned (CV_8UC1, 0/255), so that
// another test can decide them.
cv::Mat takeSmallerComponents(cv::Mat& mask, const CleanupOptions& options);

}  // namespace voxcap

#include "voxcap/silhouette/mask_cleanup.h"

#include <algorithm>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace voxcap {
namespace {

cv::Mat disk(int radius) {
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
}

void keepLargestComponents(cv::Mat& mask, int max_components, double min_fraction) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  if (n <= 2 && max_components != 0) return;  // background plus at most one component
  std::vector<int> order(n - 1);
  std::iota(order.begin(), order.end(), 1);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
  });
  std::vector<uchar> keep(n, 0);
  const int largest = order.empty() ? 0 : stats.at<int>(order[0], cv::CC_STAT_AREA);
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (max_components > 0 && static_cast<int>(i) >= max_components) break;
    if (stats.at<int>(order[i], cv::CC_STAT_AREA) < min_fraction * largest) break;
    keep[order[i]] = 255;
  }
  for (int y = 0; y < mask.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < mask.cols; ++x) m[x] = keep[l[x]];
  }
}

void fillSmallHoles(cv::Mat& mask, double max_fraction) {
  const int area = cv::countNonZero(mask);
  if (area == 0) return;
  cv::Mat holes = 255 - mask;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(holes, labels, stats, centroids, 4, CV_32S);
  std::vector<uchar> fill(n, 0);
  for (int i = 1; i < n; ++i) {
    const int x = stats.at<int>(i, cv::CC_STAT_LEFT), y = stats.at<int>(i, cv::CC_STAT_TOP);
    const int w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    const bool touches_border = x == 0 || y == 0 || x + w == mask.cols || y + h == mask.rows;
    fill[i] = !touches_border && stats.at<int>(i, cv::CC_STAT_AREA) <= max_fraction * area;
  }
  for (int y = 0; y < mask.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < mask.cols; ++x)
      if (fill[l[x]]) m[x] = 255;
  }
}

}  // namespace

cv::Mat cleanMask(const cv::Mat& raw, const CleanupOptions& o) {
  cv::Mat mask;
  cv::threshold(raw, mask, 0, 255, cv::THRESH_BINARY);
  if (o.open_radius_px > 0) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, disk(o.open_radius_px));
  if (o.close_radius_px > 0)
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, disk(o.close_radius_px), cv::Point(-1, -1), 1,
                     cv::BORDER_CONSTANT, cv::Scalar(0));
  keepLargestComponents(mask, o.max_components, o.min_component_fraction);
  if (o.max_hole_fraction > 0) fillSmallHoles(mask, o.max_hole_fraction);
  return mask;
}

}  // namespace voxcap

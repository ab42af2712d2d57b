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

// The connected components of `mask` (labels, 0 for its zero pixels) and each one's area.
// OpenCV's connectedComponentsWithStats also takes bounding boxes and centroids, at ten times the
// cost of the labelling itself.
int labelAreas(const cv::Mat& mask, int connectivity, cv::Mat& labels, std::vector<int>& areas) {
  const int n = cv::connectedComponents(mask, labels, connectivity, CV_32S);
  areas.assign(n, 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x) ++areas[l[x]];
  }
  return n;
}

// Each pixel of `mask` set to `value[label]`.
void paint(cv::Mat& mask, const cv::Mat& labels, const std::vector<uchar>& value, bool only_set) {
  for (int y = 0; y < mask.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < mask.cols; ++x)
      if (!only_set || value[l[x]]) m[x] = value[l[x]];
  }
}

void keepLargestComponents(cv::Mat& mask, int max_components, double min_fraction) {
  if (max_components == 0 && min_fraction <= 0) return;  // every component kept: no labels needed
  cv::Mat labels;
  std::vector<int> areas;
  const int n = labelAreas(mask, 8, labels, areas);
  if (n <= 2 && max_components != 0) return;  // background plus at most one component
  std::vector<int> order(n - 1);
  std::iota(order.begin(), order.end(), 1);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return areas[a] > areas[b]; });
  std::vector<uchar> keep(n, 0);
  const int largest = order.empty() ? 0 : areas[order[0]];
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (max_components > 0 && static_cast<int>(i) >= max_components) break;
    if (areas[order[i]] < min_fraction * largest) break;
    keep[order[i]] = 255;
  }
  paint(mask, labels, keep, false);
}

void fillSmallHoles(cv::Mat& mask, double max_fraction) {
  const int area = cv::countNonZero(mask);
  if (area == 0) return;
  cv::Mat labels;
  std::vector<int> areas;
  const int n = labelAreas(255 - mask, 4, labels, areas);
  // A hole that reaches the border is the background round the person, not a hole.
  std::vector<uchar> border(n, 0);
  for (int x = 0; x < labels.cols; ++x)
    border[labels.at<int>(0, x)] = border[labels.at<int>(labels.rows - 1, x)] = 1;
  for (int y = 0; y < labels.rows; ++y)
    border[labels.at<int>(y, 0)] = border[labels.at<int>(y, labels.cols - 1)] = 1;
  std::vector<uchar> fill(n, 0);
  for (int i = 1; i < n; ++i) fill[i] = !border[i] && areas[i] <= max_fraction * area ? 255 : 0;
  paint(mask, labels, fill, true);
}

}  // namespace

cv::Mat cleanMask(const cv::Mat& raw, const CleanupOptions& o) {
  cv::Mat mask;
  cv::threshold(raw, mask, 0, 255, cv::THRESH_BINARY);
  auto open = [&] {
    if (o.open_radius_px > 0) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, disk(o.open_radius_px));
  };
  auto close = [&](cv::Mat& m) {
    if (o.close_radius_px <= 0) return;
    cv::Mat closed;
    cv::morphologyEx(m, closed, cv::MORPH_CLOSE, disk(o.close_radius_px), cv::Point(-1, -1), 1,
                     cv::BORDER_CONSTANT, cv::Scalar(0));
    closed.copyTo(m);
  };
  if (o.close_first) close(mask);
  open();
  // The rest works on the mask's bounding box, with room for a closing: nothing outside it
  // changes, and the person is a small part of the image.
  const cv::Rect box = cv::boundingRect(mask);
  if (box.empty()) return mask;
  const int pad = 2 * std::max(0, o.close_radius_px) + 2;
  const cv::Rect roi =
      cv::Rect(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad) &
      cv::Rect(0, 0, mask.cols, mask.rows);
  cv::Mat part = mask(roi);  // a view: what is done to it is done to the mask
  if (!o.close_first) close(part);
  keepLargestComponents(part, o.max_components, o.min_component_fraction);
  // A hole reaching the box's border reaches the background round the person.
  if (o.max_hole_fraction > 0) fillSmallHoles(part, o.max_hole_fraction);
  return mask;
}

cv::Mat takeSmallerComponents(cv::Mat& mask, const CleanupOptions& o) {
  cv::Mat rest = cv::Mat::zeros(mask.size(), CV_8UC1);
  const cv::Rect box = cv::boundingRect(mask);
  if (box.empty()) return rest;
  cv::Mat part = mask(box);
  const cv::Mat all = part.clone();
  keepLargestComponents(part, o.max_components, o.min_component_fraction);
  rest(box).setTo(255, all & ~part);
  return rest;
}

}  // namespace voxcap

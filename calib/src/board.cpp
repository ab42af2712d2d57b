#include "voxcap/calib/board.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "voxcap/core/error.h"

namespace voxcap {

cv::Size ChessboardSpec::parsePattern(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 2 || h < 2)
    throw Error("board pattern '" + text + "': expected COLSxROWS of inner corners, e.g. 9x6 (a board of 10 x 7 squares)");
  return {w, h};
}

std::vector<cv::Point3f> ChessboardSpec::objectPoints() const {
  std::vector<cv::Point3f> pts;
  for (int r = 0; r < inner_corners.height; ++r)
    for (int c = 0; c < inner_corners.width; ++c)
      pts.emplace_back(static_cast<float>(c * square_m), static_cast<float>(r * square_m), 0.0f);
  return pts;
}

std::string ChessboardSpec::text() const {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%dx%d inner corners, %.3f m squares", inner_corners.width, inner_corners.height, square_m);
  return buf;
}

namespace {

// Mean grey level of a 3x3 patch around p (clamped to the image).
double sampleAt(const cv::Mat& grey, const cv::Point2f& p) {
  double sum = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = std::clamp(static_cast<int>(std::lround(p.x)) + dx, 0, grey.cols - 1);
      const int y = std::clamp(static_cast<int>(std::lround(p.y)) + dy, 0, grey.rows - 1);
      sum += grey.at<uchar>(y, x);
    }
  return sum / 9;
}

// OpenCV's detectors return the corners starting from any of the board's four corners (and the
// two detectors disagree). Put them in one order, fixed by the board itself: rows of `w` corners,
// x to y turning clockwise in the image (the board seen from its front), and the outer square
// diagonal to the first corner the light one of its pair (for a board with one even and one odd
// count the 180-degree turn then changes that colour, so the order is unique).
void canonicalOrder(const cv::Mat& grey, cv::Size pattern, std::vector<cv::Point2f>& corners) {
  const int w = pattern.width, h = pattern.height;
  auto at = [&](const std::vector<cv::Point2f>& c, int col, int row) { return c[static_cast<std::size_t>(row * w + col)]; };
  std::vector<cv::Point2f> best;
  double best_contrast = -1e9;
  for (int flip = 0; flip < 4; ++flip) {
    std::vector<cv::Point2f> c(corners.size());
    for (int r = 0; r < h; ++r)
      for (int k = 0; k < w; ++k) {
        const int sc = (flip & 1) ? w - 1 - k : k, sr = (flip & 2) ? h - 1 - r : r;
        c[static_cast<std::size_t>(r * w + k)] = corners[static_cast<std::size_t>(sr * w + sc)];
      }
    const cv::Point2f x = at(c, 1, 0) - at(c, 0, 0), y = at(c, 0, 1) - at(c, 0, 0);
    if (x.x * y.y - x.y * y.x <= 0) continue;  // mirrored: not the board's front
    // The squares around the first corner, by the local grid of its four nearest corners.
    const std::vector<cv::Point2f> grid{{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    const std::vector<cv::Point2f> image{at(c, 0, 0), at(c, 1, 0), at(c, 0, 1), at(c, 1, 1)};
    const cv::Mat H = cv::getPerspectiveTransform(grid, image);
    std::vector<cv::Point2f> probes{{-0.5f, -0.5f}, {0.5f, -0.5f}}, px;
    cv::perspectiveTransform(probes, px, H);
    const double contrast = sampleAt(grey, px[0]) - sampleAt(grey, px[1]);
    if (contrast > best_contrast) best_contrast = contrast, best = c;
  }
  if (!best.empty()) corners = best;
}

}  // namespace

std::vector<cv::Point2f> findBoardCorners(const cv::Mat& image, const ChessboardSpec& spec) {
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else grey = image;
  std::vector<cv::Point2f> corners;
  // The classic detector first: fast, and the more accurate on tilted boards; the sector-based one
  // finds boards the classic one misses (small, oblique ones such as a board on the floor).
  if (!cv::findChessboardCorners(grey, spec.inner_corners, corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK)) {
    corners.clear();
    if (!cv::findChessboardCornersSB(grey, spec.inner_corners, corners, cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_ACCURACY))
      return {};
  }
  // Sub-pixel refinement for both (it is what makes the sector-based detector's corners on a
  // board seen at a grazing angle 3x closer), with a window that stays inside the squares: squares
  // a few pixels high and a window reaching the next corner bias the result.
  double spacing = 1e9;
  const int w = spec.inner_corners.width;
  for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
    if ((i + 1) % w != 0) spacing = std::min(spacing, cv::norm(corners[i + 1] - corners[i]));
    if (i + w < corners.size()) spacing = std::min(spacing, cv::norm(corners[i + w] - corners[i]));
  }
  const int half = std::clamp(static_cast<int>(0.35 * spacing), 2, 5);
  cv::cornerSubPix(grey, corners, {half, half}, {-1, -1}, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  canonicalOrder(grey, spec.inner_corners, corners);
  return corners;
}

std::vector<std::string> patternsFoundInstead(const cv::Mat& image, const ChessboardSpec& spec) {
  const int w = spec.inner_corners.width, h = spec.inner_corners.height;
  std::set<std::pair<int, int>> tried;
  std::vector<std::string> found;
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{{w - 1, h - 1}, {w - 1, h}, {w, h - 1}, {w + 1, h}, {w, h + 1},
                                                             {w + 1, h + 1}}) {
    if (a < 2 || b < 2 || (a == w && b == h) || !tried.insert({a, b}).second) continue;
    ChessboardSpec other = spec;
    other.inner_corners = {a, b};
    if (!findBoardCorners(image, other).empty()) found.push_back(std::to_string(a) + "x" + std::to_string(b));
  }
  return found;
}

}  // namespace voxcap

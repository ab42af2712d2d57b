#include "voxcap/calib/board.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "voxcap/core/error.h"

namespace voxcap {

cv::Size BoardSpec::parsePattern(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 2 || h < 2)
    throw Error("board pattern '" + text +
                "': expected COLSxROWS of inner corners, e.g. 9x6 (a board of 10 x 7 squares)");
  return {w, h};
}

namespace {

struct NamedDictionary {
  const char* name;
  cv::aruco::PREDEFINED_DICTIONARY_NAME id;
  int size;
};
const NamedDictionary kDictionaries[] = {
    {"DICT_4X4_50", cv::aruco::DICT_4X4_50, 50},
    {"DICT_4X4_100", cv::aruco::DICT_4X4_100, 100},
    {"DICT_4X4_250", cv::aruco::DICT_4X4_250, 250},
    {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000, 1000},
    {"DICT_5X5_50", cv::aruco::DICT_5X5_50, 50},
    {"DICT_5X5_100", cv::aruco::DICT_5X5_100, 100},
    {"DICT_5X5_250", cv::aruco::DICT_5X5_250, 250},
    {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000, 1000},
    {"DICT_6X6_50", cv::aruco::DICT_6X6_50, 50},
    {"DICT_6X6_100", cv::aruco::DICT_6X6_100, 100},
    {"DICT_6X6_250", cv::aruco::DICT_6X6_250, 250},
    {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000, 1000},
    {"DICT_7X7_50", cv::aruco::DICT_7X7_50, 50},
    {"DICT_7X7_100", cv::aruco::DICT_7X7_100, 100},
    {"DICT_7X7_250", cv::aruco::DICT_7X7_250, 250},
    {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000, 1000},
    {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL, 1024}};

const NamedDictionary& namedDictionary(const std::string& name) {
  for (const NamedDictionary& d : kDictionaries)
    if (name == d.name) return d;
  std::string valid;
  for (const NamedDictionary& d : kDictionaries)
    valid += (valid.empty() ? "" : ", ") + std::string(d.name);
  throw Error("unknown ArUco dictionary '" + name + "' (valid: " + valid + ")");
}

cv::Ptr<cv::aruco::CharucoBoard> charucoBoard(const BoardSpec& spec) {
  return cv::aruco::CharucoBoard::create(
      spec.inner_corners.width + 1, spec.inner_corners.height + 1,
      static_cast<float>(spec.square_m), static_cast<float>(spec.marker_m),
      cv::aruco::getPredefinedDictionary(namedDictionary(spec.dictionary).id));
}

}  // namespace

BoardSpec BoardSpec::charuco(cv::Size squares, double square_m, double marker_m,
                             const std::string& dictionary) {
  if (squares.width < 3 || squares.height < 3)
    throw Error("a ChArUco board needs at least 3 x 3 squares");
  if (!(square_m > 0) || !(marker_m > 0) || marker_m >= square_m)
    throw Error("ChArUco: the marker side (" + std::to_string(marker_m) +
                " m) must be positive and smaller than the square's (" + std::to_string(square_m) +
                " m)");
  const NamedDictionary& d = namedDictionary(dictionary);
  const int markers = squares.width * squares.height / 2;
  if (markers > d.size)
    throw Error("ChArUco: a board of " + std::to_string(squares.width) + "x" +
                std::to_string(squares.height) + " squares has " + std::to_string(markers) +
                " markers, more than " + dictionary + " holds");
  BoardSpec spec;
  spec.type = BoardType::Charuco;
  spec.inner_corners = {squares.width - 1, squares.height - 1};
  spec.square_m = square_m;
  spec.marker_m = marker_m;
  spec.dictionary = dictionary;
  return spec;
}

int cornersSeen(const std::vector<cv::Point2f>& corners) {
  int n = 0;
  for (const cv::Point2f& p : corners) n += cornerSeen(p);
  return n;
}

int BoardSpec::minCorners() const { return type == BoardType::Charuco ? 6 : inner_corners.area(); }

cv::Rect2d BoardSpec::outline() const {
  const double w = inner_corners.width * square_m, h = inner_corners.height * square_m,
               s = square_m;
  if (type == BoardType::Charuco)
    return {-s, -s, w + 3 * s, h + 3 * s};        // squares [0, (w+1) s], a margin of one square
  return {-2 * s, -2 * s, w + 3 * s, h + 3 * s};  // squares [-s, w s], a margin of one square
}

std::vector<cv::Point3f> BoardSpec::objectPoints() const {
  if (type == BoardType::Charuco) return charucoBoard(*this)->chessboardCorners;
  std::vector<cv::Point3f> pts;
  for (int r = 0; r < inner_corners.height; ++r)
    for (int c = 0; c < inner_corners.width; ++c)
      pts.emplace_back(static_cast<float>(c * square_m), static_cast<float>(r * square_m), 0.0f);
  return pts;
}

std::string BoardSpec::text() const {
  char buf[160];
  if (type == BoardType::Charuco)
    std::snprintf(buf, sizeof(buf), "ChArUco %dx%d squares, %.3f m squares, %.3f m markers, %s",
                  inner_corners.width + 1, inner_corners.height + 1, square_m, marker_m,
                  dictionary.c_str());
  else
    std::snprintf(buf, sizeof(buf), "%dx%d inner corners, %.3f m squares", inner_corners.width,
                  inner_corners.height, square_m);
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
  auto at = [&](const std::vector<cv::Point2f>& c, int col, int row) {
    return c[static_cast<std::size_t>(row * w + col)];
  };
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

// Sub-pixel refinement of the seen corners (rows of `w`), with a window that stays inside the
// squares: a board seen at a grazing angle (on the floor, from far) has squares a few pixels high,
// and a window reaching the next corner biases the result. It is what makes the sector-based
// detector's corners on such a board 3x closer, and ChArUco's 4x.
void refineCorners(const cv::Mat& grey, int w, std::vector<cv::Point2f>& corners) {
  double spacing = 1e9;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (!cornerSeen(corners[i])) continue;
    if ((i + 1) % w != 0 && i + 1 < corners.size() && cornerSeen(corners[i + 1]))
      spacing = std::min(spacing, cv::norm(corners[i + 1] - corners[i]));
    if (i + w < corners.size() && cornerSeen(corners[i + w]))
      spacing = std::min(spacing, cv::norm(corners[i + w] - corners[i]));
  }
  if (spacing > 1e8) return;
  const int half = std::clamp(static_cast<int>(0.35 * spacing), 2, 5);
  std::vector<cv::Point2f> seen;
  for (const cv::Point2f& p : corners)
    if (cornerSeen(p)) seen.push_back(p);
  cv::cornerSubPix(grey, seen, {half, half}, {-1, -1},
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  std::size_t k = 0;
  for (cv::Point2f& p : corners)
    if (cornerSeen(p)) p = seen[k++];
}

}  // namespace

std::vector<cv::Point2f> findBoardCorners(const cv::Mat& image, const BoardSpec& spec) {
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    grey = image;
  std::vector<cv::Point2f> corners;
  if (spec.type == BoardType::Charuco) {
    const cv::Ptr<cv::aruco::CharucoBoard> board = charucoBoard(spec);
    std::vector<std::vector<cv::Point2f>> marker_corners, rejected;
    std::vector<int> marker_ids, ids;
    cv::aruco::detectMarkers(grey, board->dictionary, marker_corners, marker_ids,
                             cv::aruco::DetectorParameters::create(), rejected);
    if (marker_ids.empty()) return {};
    std::vector<cv::Point2f> found;
    cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, grey, board, found, ids);
    if (static_cast<int>(found.size()) < spec.minCorners()) return {};
    const float nan = std::numeric_limits<float>::quiet_NaN();
    corners.assign(board->chessboardCorners.size(), cv::Point2f(nan, nan));
    for (std::size_t i = 0; i < ids.size(); ++i)
      corners[static_cast<std::size_t>(ids[i])] = found[i];
    refineCorners(grey, spec.inner_corners.width, corners);
    return corners;
  }
  // The classic detector first: fast, and the more accurate on tilted boards; the sector-based one
  // finds boards the classic one misses (small, oblique ones such as a board on the floor).
  if (!cv::findChessboardCorners(
          grey, spec.inner_corners, corners,
          cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK)) {
    corners.clear();
    if (!cv::findChessboardCornersSB(grey, spec.inner_corners, corners,
                                     cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_ACCURACY))
      return {};
  }
  refineCorners(grey, spec.inner_corners.width, corners);
  canonicalOrder(grey, spec.inner_corners, corners);
  return corners;
}

cv::Mat boardImage(const BoardSpec& spec, int pps) {
  const cv::Rect2d o = spec.outline();
  const int cols = static_cast<int>(std::lround(o.width / spec.square_m * pps));
  const int rows = static_cast<int>(std::lround(o.height / spec.square_m * pps));
  cv::Mat img(rows, cols, CV_8UC1, cv::Scalar(255));
  const int w = spec.inner_corners.width + 1, h = spec.inner_corners.height + 1;  // squares
  if (spec.type == BoardType::Charuco) {
    cv::Mat squares;
    charucoBoard(spec)->draw(cv::Size(w * pps, h * pps), squares, 0, 1);
    squares.copyTo(img(cv::Rect(pps, pps, w * pps, h * pps)));
    return img;
  }
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      if ((r + c) % 2 == 1) img(cv::Rect((c + 1) * pps, (r + 1) * pps, pps, pps)).setTo(0);
  return img;
}

std::vector<std::string> patternsFoundInstead(const cv::Mat& image, const BoardSpec& spec) {
  if (spec.type != BoardType::Chessboard || image.empty()) return {};
  const int w = spec.inner_corners.width, h = spec.inner_corners.height;
  std::set<std::pair<int, int>> tried;
  std::vector<std::string> found;
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{
           {w - 1, h - 1}, {w - 1, h}, {w, h - 1}, {w + 1, h}, {w, h + 1}, {w + 1, h + 1}}) {
    if (a < 2 || b < 2 || (a == w && b == h) || !tried.insert({a, b}).second) continue;
    BoardSpec other = spec;
    other.inner_corners = {a, b};
    if (!findBoardCorners(image, other).empty())
      found.push_back(std::to_string(a) + "x" + std::to_string(b));
  }
  return found;
}

}  // namespace voxcap

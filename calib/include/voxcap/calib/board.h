#pragma once
// The calibration target: a chessboard of `inner_corners` (columns x rows of inner corners, as
// OpenCV counts them: a board of 10 x 7 squares has 9 x 6) and squares `square_m` metres wide.
// Board frame: origin at the first inner corner, x along a row, y down the columns, z = x cross y
// (into the board's back when it faces the camera). Corners are found with OpenCV and returned
// in OpenCV's pixel convention (centre of pixel (i, j) at (i, j); voxcap adds 0.5, core/camera.h).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace voxcap {

struct ChessboardSpec {
  cv::Size inner_corners{9, 6};
  double square_m = 0.1;

  // "9x6" -> 9 x 6 inner corners; throws voxcap::Error naming the text.
  static cv::Size parsePattern(const std::string& text);
  std::vector<cv::Point3f> objectPoints() const;  // board frame, metres, in OpenCV's corner order
  // A board whose inner-corner counts are both even or both odd looks the same turned by 180
  // degrees: its corners may come in either order, so views cannot be chained reliably.
  bool symmetric() const { return (inner_corners.width + inner_corners.height) % 2 == 0; }
  std::string text() const;  // "9x6 inner corners, 0.100 m squares"
};

// Corners of the board in a (grey or colour) image, sub-pixel refined, in the board's own order
// (see board.cpp: the first corner is fixed by the colours, whichever way the board is turned);
// empty if not found.
std::vector<cv::Point2f> findBoardCorners(const cv::Mat& image, const ChessboardSpec& spec);

// When the board is not found with its pattern: the nearby patterns (the square counts instead of
// the inner corners, one more or less) that are found in `image`, as "10x7" texts.
std::vector<std::string> patternsFoundInstead(const cv::Mat& image, const ChessboardSpec& spec);

}  // namespace voxcap

#pragma once
// The calibration target: a chessboard, or a ChArUco board (a chessboard with ArUco markers in its
// white squares, OpenCV's aruco module: every corner is identified, so a board partly out of view
// or turned any way still counts).
//
// Chessboard: `inner_corners` (columns x rows of inner corners as OpenCV counts them: a board of
// 10 x 7 squares has 9 x 6) and squares `square_m` metres wide. Board frame: origin at the first
// inner corner, x along a row, y down the columns, z = x cross y (into the board's back as it faces
// the camera).
// ChArUco: the same `inner_corners` (squares - 1), `marker_m` and the marker dictionary; board
// frame OpenCV's (origin at the board's outer corner, corner i at ((i % w) + 1, (i / w) + 1)
// squares).
//
// Corners are returned in OpenCV's pixel convention (the centre of pixel (i, j) at (i, j), voxcap's
// too: core/camera.h), one entry per board corner in objectPoints() order; a corner not seen
// (ChArUco only) is NaN.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace voxcap {

enum class BoardType { Chessboard, Charuco };

struct BoardSpec {
  BoardType type = BoardType::Chessboard;
  cv::Size inner_corners{9, 6};
  double square_m = 0.1;
  double marker_m = 0.075;                  // ChArUco
  std::string dictionary = "DICT_5X5_100";  // ChArUco: an OpenCV predefined dictionary

  // "9x6" -> 9 x 6; throws voxcap::Error naming the text.
  static cv::Size parsePattern(const std::string& text);
  // A ChArUco board of `squares` (columns x rows of squares). Throws for an unknown dictionary or
  // one too small for the board's markers.
  static BoardSpec charuco(cv::Size squares, double square_m, double marker_m,
                           const std::string& dictionary);

  std::vector<cv::Point3f> objectPoints() const;  // board frame, metres
  // A chessboard whose inner-corner counts are both even or both odd looks the same turned by 180
  // degrees: its corners may come in either order, so views cannot be chained reliably.
  bool symmetric() const {
    return type == BoardType::Chessboard && (inner_corners.width + inner_corners.height) % 2 == 0;
  }
  // The physical board with its white margin (board frame, metres): for rendering and framing.
  cv::Rect2d outline() const;
  std::string text() const;  // "9x6 inner corners, 0.100 m squares"
  // Fewest corners that make a usable view (all of them for a chessboard).
  int minCorners() const;
};

inline bool cornerSeen(const cv::Point2f& p) { return p.x == p.x && p.y == p.y; }
int cornersSeen(const std::vector<cv::Point2f>& corners);

// Corners of the board in a (grey or colour) image, sub-pixel refined, in objectPoints() order; a
// chessboard's in its own order whichever way it is turned (board.cpp); empty when not found or
// fewer than minCorners() are seen.
std::vector<cv::Point2f> findBoardCorners(const cv::Mat& image, const BoardSpec& spec);

// The board as an image (CV_8UC1) covering outline(), `px_per_square` pixels per square: to print,
// and the texture of rendered ChArUco views.
cv::Mat boardImage(const BoardSpec& spec, int px_per_square);

// When a chessboard is not found with its pattern: the nearby patterns (the square counts instead
// of the inner corners, one more or less) that are found in `image`, as "10x7" texts.
std::vector<std::string> patternsFoundInstead(const cv::Mat& image, const BoardSpec& spec);

}  // namespace voxcap

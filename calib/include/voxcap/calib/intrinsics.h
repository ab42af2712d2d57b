#pragma once
// Intrinsics by Zhang's method (cv::calibrateCamera) from views of a chessboard, with the report a
// user needs: RMS reprojection error, the error of every view, the views rejected and why, and
// warnings (too few views, a symmetric board, a board that covers only part of the image).

#include <string>
#include <vector>

#include "voxcap/calib/board.h"
#include "voxcap/core/camera.h"

namespace voxcap {

struct BoardView {
  std::string name;                  // image file, for messages
  std::vector<cv::Point2f> corners;  // OpenCV pixel convention; empty: the board was not found
};

struct IntrinsicsOptions {
  double max_view_error_px = 1.0;   // reject views whose RMS error exceeds this...
  double max_view_error_ratio = 3;  // ...and is over this many times the median view's
  int min_views = 4;                // fail below this many usable views
  int recommended_views = 15;       // warn below this many
  bool fix_k3 = true;               // k3 is rarely needed and often overfits
};

struct ViewError {
  std::string name;
  double rms_px = 0;
};

struct IntrinsicsResult {
  Camera camera;  // K (voxcap's pixel convention) and dist; extrinsics left at identity
  double rms_px = 0;
  std::vector<ViewError> views;     // the views used, with their errors
  std::vector<ViewError> rejected;  // dropped as outliers
  std::vector<std::string> not_found;
  std::vector<std::string> warnings;
  std::string report() const;  // lines for the terminal
};

// Detects the board in each image (paths) of one camera and calibrates it. Throws voxcap::Error
// naming the images when too few show the board, with the patterns that are found instead.
IntrinsicsResult calibrateIntrinsics(const std::string& camera_name,
                                     const std::vector<std::string>& images, const BoardSpec& spec,
                                     const IntrinsicsOptions& options = {});
// The same from corners already found (`size`: the image size).
IntrinsicsResult calibrateFromViews(const std::string& camera_name, cv::Size size,
                                    const std::vector<BoardView>& views, const BoardSpec& spec,
                                    const IntrinsicsOptions& options = {});

// OpenCV's camera matrix of a voxcap camera and back (the same numbers: one pixel convention).
cv::Matx33d opencvK(const Camera& camera);
Eigen::Matrix3d voxcapK(const cv::Matx33d& K);

}  // namespace voxcap

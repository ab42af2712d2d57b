#pragma once
// Extrinsics of a whole rig from chessboard views seen by several cameras at once.
// World frame: the board lying on the floor (the "floor" view) — origin at its first inner corner,
// x along its rows, Z up out of the floor, metres. Cameras that do not see the floor board are
// chained in through views shared with cameras already placed (a board held up between them);
// then every camera pose and board pose is refined together (bundle adjustment of the
// reprojection error, the floor board held fixed).

#include <map>
#include <string>
#include <vector>

#include "voxcap/calib/board.h"
#include "voxcap/core/camera.h"

namespace voxcap {

// One moment: the board's corners in each camera that saw it (OpenCV pixel convention).
struct RigView {
  std::string name;
  std::map<std::string, std::vector<cv::Point2f>> corners;  // camera name -> corners
};

struct RigCalibrationResult {
  Rig rig;
  std::vector<std::string> placement;          // how each camera was placed, one line each
  std::map<std::string, double> rms_px;        // per camera, over all its views, after refinement
  std::map<std::string, Rigid3d> board_poses;  // world_from_board of every view
  std::vector<std::string> warnings;
  std::string report() const;
};

// `cameras`: calibrated intrinsics (extrinsics ignored). Throws voxcap::Error when the floor view
// has no camera, or a camera shares no view with the placed ones (naming it and what to do).
RigCalibrationResult calibrateRig(const std::vector<Camera>& cameras, const RigView& floor,
                                  const std::vector<RigView>& views, const BoardSpec& spec,
                                  bool refine = true);

// The board's pose in one camera (OpenCV's solvePnP on voxcap's camera), cam_from_board.
Rigid3d boardPoseInCamera(const Camera& camera, const std::vector<cv::Point2f>& corners,
                          const BoardSpec& spec);

// RMS distance (px) between corners and the board's corners projected through the camera.
double reprojectionRms(const Camera& camera, const Rigid3d& world_from_board,
                       const std::vector<cv::Point2f>& corners, const BoardSpec& spec);

}  // namespace voxcap

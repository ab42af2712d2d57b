#pragma once
// Synthetic calibration images: a chessboard (with a white border one square wide) seen by a
// camera through its full model, lens distortion included, anti-aliased by supersampling, over a
// plain grey background. The board has a front only: seen from behind it is plain grey.
// The ground truth for the calibration tests and `voxcap calibrate synth`.

#include <opencv2/core.hpp>

#include "voxcap/calib/board.h"
#include "voxcap/core/camera.h"

namespace voxcap {

// `world_from_board`: where the board is (board frame of board.h). CV_8UC1.
cv::Mat renderBoard(const Camera& camera, const BoardSpec& spec, const Rigid3d& world_from_board,
                    int supersample = 3);

}  // namespace voxcap

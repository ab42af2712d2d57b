#pragma once
// `voxcap calibrate check`: how well a rig still fits board images (a session's floor and views).

#include <map>
#include <string>
#include <vector>

#include "voxcap/calib/board.h"
#include "voxcap/core/camera.h"

namespace voxcap {

struct RigCheck {
  struct Entry {
    std::string view, camera;
    double rms_px = 0;
  };
  std::vector<Entry> entries;  // every (view, camera) where the board was found
  std::map<std::string, double> camera_rms_px;
  std::vector<std::string>
      warnings;  // cameras off by more than `tolerance_px`, views seen by one camera
  std::string report() const;
};
// For every floor or shared view and each camera that sees it: the board's pose fitted to the
// other cameras, then this camera's reprojection error. A camera moved since calibration stands
// out.
RigCheck checkRig(const Rig& rig, const std::string& dir, const BoardSpec& spec,
                  double tolerance_px = 1.0);

}  // namespace voxcap

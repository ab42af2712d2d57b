#pragma once
// A calibration session on disk, and the whole calibration of a rig from it:
//
//   <dir>/intrinsics/<camera>/*.png|jpg   many views of the board, per camera (Zhang's method)
//   <dir>/floor/<camera>.png              the board lying on the floor, seen at once by the cameras
//                                         (it defines the world: origin, x axis, Z up)
//   <dir>/views/<name>/<camera>.png       optional: the board held up and seen at once by several
//                                         cameras, to chain cameras that do not see the floor board
//
// `voxcap calibrate` runs calibrateSession; `voxcap calibrate check` runs checkRig (rig_check.h) on
// a session's floor and views; `voxcap calibrate synth` writes one rendered from a known rig
// (synthetic_session.h).

#include <map>
#include <string>
#include <vector>

#include "voxcap/calib/board.h"
#include "voxcap/calib/intrinsics.h"
#include "voxcap/calib/rig_calibration.h"

namespace voxcap {

struct CalibrationFolder {
  std::map<std::string, std::vector<std::string>> intrinsics;       // camera -> image paths
  std::map<std::string, std::string> floor;                         // camera -> image path
  std::map<std::string, std::map<std::string, std::string>> views;  // view -> camera -> image path
};
// Throws voxcap::Error naming the folder and the layout above when it is not there.
CalibrationFolder scanCalibrationFolder(const std::string& dir);

// The board's corners in each image of a simultaneous view (unfound boards leave a camera out).
RigView detectRigView(const std::string& name, const std::map<std::string, std::string>& images,
                      const BoardSpec& spec);
// The floor view (named "floor", first) and then every shared view of a session, detected.
std::vector<RigView> detectRigViews(const CalibrationFolder& folder, const BoardSpec& spec);

struct SessionResult {
  std::vector<IntrinsicsResult> intrinsics;  // empty when the intrinsics came from a rig file
  RigCalibrationResult rig;
  std::string report() const;
};

// `known_intrinsics`: cameras whose K and dist to keep (from a rig.yaml); the others are
// calibrated from intrinsics/<camera>/. `overlay_dir` (optional): the floor images with the
// world axes drawn, to see where the origin and the axes ended up.
SessionResult calibrateSession(const std::string& dir, const BoardSpec& spec,
                               const IntrinsicsOptions& options = {},
                               const std::vector<Camera>& known_intrinsics = {},
                               const std::string& overlay_dir = "");

}  // namespace voxcap

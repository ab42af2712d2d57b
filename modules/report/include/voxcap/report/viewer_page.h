#pragma once
// The report's 3D view: <out>/viewer/ holds three.js (Debian's libjs-three, r111, MIT licence;
// docs/third-party.md), OrbitControls, viewer.js (modules/report/viewer/) and data.js, the run's
// frames as one JavaScript object: per-frame joints (as joints.csv has them), the ground truth and
// Eq. (7) error when the dataset has them, the thinned voxel hulls (hull_recorder.h) and the rig's
// cameras as frusta. Scripts, not fetched JSON, so that the page works opened from disk.

#include <optional>
#include <string>
#include <vector>

#include "voxcap/core/camera.h"
#include "voxcap/eval/pose_error.h"
#include "voxcap/io/pose_track.h"
#include "voxcap/report/hull_recorder.h"

namespace voxcap {

struct ViewerInputs {
  const Rig* rig = nullptr;
  const PoseTrack* poses = nullptr;
  std::vector<PoseRow> truth;        // empty: the dataset has none
  const EvalResult* eval = nullptr;  // per-frame error under the slider, if any
  const std::vector<FrameHull>* hulls = nullptr;
};

// The page's data: "window.VOXCAP_VIEWER = {...};".
std::string viewerDataJs(const ViewerInputs& in);

// The folder three.min.js is read from: $VOXCAP_THREE_DIR if set, else the one found at build time
// (CMake's VOXCAP_THREE_DIR, /usr/share/javascript/three by default).
std::string threeJsDir();

// Writes <out_dir>/viewer/. Returns an empty string, or why there is no 3D view (three.js not
// found); never writes a page that would fail to load.
std::string writeViewer(const std::string& out_dir, const ViewerInputs& in);

// The HTML the report embeds where the 3D view goes (after writeViewer succeeded).
std::string viewerHtml();

}  // namespace voxcap

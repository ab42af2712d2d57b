#pragma once
// Overlays of a run: for each camera, the tracked skeleton and body cylinders drawn over the colour
// frame (or the silhouette where the dataset has no images), as PNG frames and, when OpenCV can
// write one, a video per camera (MP4, else MJPEG AVI).

#include <string>
#include <vector>

#include "voxcap/io/pose_track.h"
#include "voxcap/io/dataset.h"

namespace voxcap {

struct OverlayOutputs {
  std::vector<std::string> pngs;    // <dir>/<camera>/<frame>.png
  std::vector<std::string> videos;  // <dir>/<camera>.mp4 or .avi
};

// Draws the frames listed (all of the track's frames when `frames` is empty) into `dir`; with
// `video`, also one video per camera of the frames drawn. A frame or camera that cannot be read is
// drawn black (and logged), never fatal.
OverlayOutputs writeOverlays(const Dataset& dataset, const PoseTrack& track, const std::string& dir,
                             const std::vector<int>& frames, bool video);

// About `count` frames spread over the track, preferring frames with a pose.
std::vector<int> sampleFrames(const PoseTrack& track, int count);

}  // namespace voxcap

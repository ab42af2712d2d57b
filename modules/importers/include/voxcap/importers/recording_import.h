#pragma once
// A recording (a calibrated rig and, per camera, a video file or an image folder with a frame
// offset) turned into a dataset of the spec (../shared/spec/dataset-format.md): rig.yaml, every
// camera's colour frames in image/, background.png and silhouettes extracted from the frames
// (modules/silhouette). A frame a camera lacks or cannot decode is reported and left out for that
// camera; the rest of the sequence is imported.

#include <functional>
#include <string>
#include <vector>

#include "voxcap/core/camera.h"
#include "voxcap/silhouette/extractor.h"

namespace voxcap {

struct CameraRecording {
  std::string camera;      // a camera name of the rig
  std::string source;      // video file or image folder
  int offset = 0;          // sequence frame f is the source's frame f + offset
  std::string background;  // optional: an empty-scene image, video or folder (median of its frames)
};

struct RecordingImport {
  Rig rig;  // cameras not in `recordings` are dropped from the dataset
  std::vector<CameraRecording> recordings;
  int first_frame = 0;               // of the sequence, after offsets
  int end_frame = -1;                // exclusive; -1: as far as every camera has frames
  std::string out;                   // dataset folder to write
  std::string image_format = "png";  // png or jpg
  bool silhouettes = true;           // extract silhouettes (else only images)
  ExtractorOptions extract;
  int median_frames = 25, median_stride = 10;  // median background when none is given
};

struct ImportSummary {
  int frames = 0;
  int cameras = 0;
  int camera_frames_missing = 0;
  std::vector<std::string> problems;  // one line each, also logged
  double seconds = 0.0;
};

// Throws voxcap::Error naming the file or camera for what cannot be imported at all.
ImportSummary importRecording(const RecordingImport& import,
                              const std::function<void(int, int)>& progress = {});

// "NAME=VALUE" -> {NAME, VALUE}; throws naming `what` (e.g. "--video") when malformed.
std::pair<std::string, std::string> splitAssignment(const std::string& text,
                                                    const std::string& what);

}  // namespace voxcap

#pragma once
// The closed set of payload types that flow between stages. A stage declares which one it takes
// and which one it gives; the pipeline checks adjacent stages agree before any frame is read.

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/voxel_grid.h"
#include "voxcap/io/dataset.h"

namespace voxcap {

enum class PayloadType { FrameSet, SilhouetteSet, Cloud, Pose };
const char* payloadTypeName(PayloadType t);

// Masks of every rig camera for one frame.
struct SilhouetteSet {
  int frame = 0;
  std::vector<cv::Mat> masks;  // CV_8UC1, 255 person / 0 background; empty Mat: camera left out
  std::vector<cv::Mat>
      labels;             // optional, CV_8UC1 BodyPart ids (0 none) per camera; empty if unlabelled
  int available() const;  // cameras with a mask
  bool labelled() const;
};

// A voxel cloud: voxel centres with `label` and `voxel_class`, and the grid they were carved on
// (every voxel is the centre of its cell, grid.cellOf).
struct CloudPayload {
  int frame = 0;
  LabelledCloud::Ptr cloud;
  VoxelGrid grid;
  double voxelSize() const { return grid.voxelSize(); }
};

// A pose estimate. `pose` may be empty (nobody found); `model` is the subject's body model once
// known.
struct PosePayload {
  int frame = 0;
  Skeleton pose;
  double fitness = 0.0;        // 0..1, how well the model explains the voxels
  bool reinitialised = false;  // this frame was (re)initialised rather than tracked
  std::optional<BodyModel> model;
};

using Payload = std::variant<FrameSet, SilhouetteSet, CloudPayload, PosePayload>;

PayloadType payloadType(const Payload& p);
int payloadFrame(const Payload& p);

}  // namespace voxcap

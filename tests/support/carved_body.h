#pragma once
// Test support: the generator's procedural body at a pose, rendered into every camera of a rig,
// carved at 2 cm (or the given size) and classified into surface / middle / interior voxels: the
// cloud the init and tracking stages get, with the pose as its exact truth.

#include <opencv2/core.hpp>
#include <vector>

#include "voxcap/carving/lookup_table.h"
#include "voxcap/carving/voxel_grid.h"
#include "voxcap/core/voxel_point.h"
#include "voxcap/pipeline/stage.h"
#include "voxcap/synth/renderer.h"

namespace voxcap::test {

class CarvedBody {
 public:
  explicit CarvedBody(const Rig& rig, double voxel_size = 0.02);
  LabelledCloud carve(const Skeleton& pose) const;
  // The body's silhouette in every camera.
  std::vector<cv::Mat> silhouettes(const Skeleton& pose) const;
  // Frame `f` as a stage after the carver sees it: the silhouettes and the cloud (frame.cloud());
  // `frames`: any frame set of the rig.
  FrameContext frame(const FrameSet& frames, const Skeleton& pose, int f) const;
  double voxelSize() const { return voxel_size_; }

 private:
  double voxel_size_;
  std::vector<BodyRenderer> renderers_;
  LookupTable table_;
};

}  // namespace voxcap::test

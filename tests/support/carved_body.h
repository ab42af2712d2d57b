#pragma once
// Test support: the generator's procedural body at a pose, rendered into every camera of a rig,
// carved at 2 cm (or the given size) and classified into surface / middle / interior voxels: the
// cloud the init and tracking stages get, with the pose as its exact truth.

#include <opencv2/core.hpp>
#include <vector>

#include "voxcap/carving/lookup_table.h"
#include "voxcap/core/voxel_grid.h"
#include "voxcap/core/voxel_point.h"
#include "voxcap/pipeline/stage.h"
#include "scene.h"
#include "voxcap/synth/renderer.h"

namespace voxcap::test {

class CarvedBody {
 public:
  explicit CarvedBody(const Rig& rig, double voxel_size = 0.02);
  LabelledCloud carve(const Skeleton& pose) const;
  // Any silhouettes of the rig's cameras (a dataset's frame), carved and classified alike.
  LabelledCloud carve(const std::vector<cv::Mat>& masks) const;
  // The body's silhouette in every camera.
  std::vector<cv::Mat> silhouettes(const Skeleton& pose) const;
  double voxelSize() const { return voxel_size_; }
  const VoxelGrid& grid() const { return table_.grid(); }

 private:
  double voxel_size_;
  std::vector<BodyRenderer> renderers_;
  LookupTable table_;
};

// A rig's stages fed the procedural body's frames: a temporary folder holding an empty dataset of
// the rig (a FrameContext needs its frame set), the stages' context (the rig, a cache folder in
// it), and frame `f` of a pose as a stage after the carver sees it: the silhouettes and the cloud.
class RenderedFrames {
 public:
  explicit RenderedFrames(const Rig& rig);
  const StageContext& context() const { return context_; }
  std::string file(const std::string& name) const { return dir_.file(name); }
  FrameContext frame(const Skeleton& pose, int f) const;

 private:
  TempDir dir_;
  StageContext context_;
  FrameSet frames_;
  CarvedBody carver_;
};

}  // namespace voxcap::test

#include "carved_body.h"

#include "voxcap/carving/carver.h"
#include "voxcap/io/dataset.h"
#include "voxcap/synth/procedural_body.h"
#include "voxcap/voxel_classes/voxel_classifier.h"

namespace voxcap::test {

CarvedBody::CarvedBody(const Rig& rig, double voxel_size)
    : voxel_size_(voxel_size),
      table_(LookupTable::build(rig, VoxelGrid(captureVolume(rig), voxel_size))) {
  for (const Camera& cam : rig.cameras) renderers_.emplace_back(cam);
}

std::vector<cv::Mat> CarvedBody::silhouettes(const Skeleton& pose) const {
  std::vector<cv::Mat> masks(renderers_.size());
  const auto body = proceduralBody(pose, BodyBuild{});
  for (std::size_t c = 0; c < renderers_.size(); ++c) renderers_[c].render(body, masks[c]);
  return masks;
}

LabelledCloud CarvedBody::carve(const Skeleton& pose) const { return carve(silhouettes(pose)); }

LabelledCloud CarvedBody::carve(const std::vector<cv::Mat>& masks) const {
  LabelledCloud::Ptr carved(new LabelledCloud);
  Carver(table_).carve(masks, {}, 0, *carved);
  VoxelClassifier classes;
  classes.setInputCloud(carved);
  classes.setGrid(table_.grid());
  LabelledCloud cloud;
  classes.filter(cloud);
  return cloud;
}

namespace {

FrameSet emptyDatasetFrames(const std::string& dir, const Rig& rig) {
  writeDataset(dir, rig, {});
  return Dataset::open(dir)->frame(0);
}

}  // namespace

RenderedFrames::RenderedFrames(const Rig& rig)
    : frames_(emptyDatasetFrames(dir_.file("ds"), rig)), carver_(rig) {
  context_.rig = rig;
  context_.cache_dir = dir_.file("cache");
}

FrameContext RenderedFrames::frame(const Skeleton& pose, int f) const {
  FrameContext frame(frames_);
  SilhouetteSet sil;
  sil.frame = f;
  sil.masks = carver_.silhouettes(pose);
  frame.latest.insert_or_assign(PayloadType::SilhouetteSet, sil);
  CloudPayload cloud;
  cloud.frame = f;
  cloud.cloud.reset(new LabelledCloud(carver_.carve(pose)));
  cloud.grid = carver_.grid();
  frame.latest.insert_or_assign(PayloadType::Cloud, cloud);
  return frame;
}

}  // namespace voxcap::test

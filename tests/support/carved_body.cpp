#include "carved_body.h"

#include "voxcap/carving/carver.h"
#include "voxcap/synth/procedural_body.h"
#include "voxcap/voxel_classes/voxel_classifier.h"

namespace voxcap::test {

CarvedBody::CarvedBody(const Rig& rig, double voxel_size)
    : voxel_size_(voxel_size), table_(LookupTable::build(rig, VoxelGrid(captureVolume(rig), voxel_size))) {
  for (const Camera& cam : rig.cameras) renderers_.emplace_back(cam);
}

std::vector<cv::Mat> CarvedBody::silhouettes(const Skeleton& pose) const {
  std::vector<cv::Mat> masks(renderers_.size());
  const auto body = proceduralBody(pose, BodyBuild{});
  for (std::size_t c = 0; c < renderers_.size(); ++c) renderers_[c].render(body, masks[c]);
  return masks;
}

LabelledCloud CarvedBody::carve(const Skeleton& pose) const {
  LabelledCloud::Ptr carved(new LabelledCloud);
  Carver(table_).carve(silhouettes(pose), {}, 0, *carved);
  VoxelClassifier classes;
  classes.setInputCloud(carved);
  classes.setVoxelSize(voxel_size_);
  LabelledCloud cloud;
  classes.filter(cloud);
  return cloud;
}

FrameContext CarvedBody::frame(const FrameSet& frames, const Skeleton& pose, int f) const {
  FrameContext frame(frames);
  SilhouetteSet sil;
  sil.frame = f;
  sil.masks = silhouettes(pose);
  frame.latest.insert_or_assign(PayloadType::SilhouetteSet, sil);
  CloudPayload cloud;
  cloud.frame = f;
  cloud.cloud.reset(new LabelledCloud(carve(pose)));
  cloud.voxel_size = voxel_size_;
  frame.latest.insert_or_assign(PayloadType::Cloud, cloud);
  return frame;
}

}  // namespace voxcap::test

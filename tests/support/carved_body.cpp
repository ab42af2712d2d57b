#include "carved_body.h"

#include "voxcap/carving/carver.h"
#include "voxcap/synth/procedural_body.h"
#include "voxcap/voxel_classes/voxel_classifier.h"

namespace voxcap::test {

CarvedBody::CarvedBody(const Rig& rig, double voxel_size)
    : voxel_size_(voxel_size), table_(LookupTable::build(rig, VoxelGrid(captureVolume(rig), voxel_size))) {
  for (const Camera& cam : rig.cameras) renderers_.emplace_back(cam);
}

LabelledCloud CarvedBody::carve(const Skeleton& pose) const {
  std::vector<cv::Mat> masks(renderers_.size());
  const auto body = proceduralBody(pose, BodyBuild{});
  for (std::size_t c = 0; c < renderers_.size(); ++c) renderers_[c].render(body, masks[c]);
  LabelledCloud::Ptr carved(new LabelledCloud);
  Carver(table_).carve(masks, {}, 0, *carved);
  VoxelClassifier classes;
  classes.setInputCloud(carved);
  classes.setVoxelSize(voxel_size_);
  LabelledCloud cloud;
  classes.filter(cloud);
  return cloud;
}

}  // namespace voxcap::test

#include "voxcap/voxel_classes/classify_stage.h"

#include <sstream>

namespace voxcap {

unsigned parseClassList(const std::string& text) {
  unsigned mask = 0;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    if (item == "surface")
      mask |= classBit(VoxelClass::Surface);
    else if (item == "middle")
      mask |= classBit(VoxelClass::Middle);
    else if (item == "interior")
      mask |= classBit(VoxelClass::Interior);
    else
      throw Error("unknown voxel class '" + item + "' (valid: surface, middle, interior)");
  }
  if (mask == 0) throw Error("no voxel class given (valid: surface, middle, interior)");
  return mask;
}

void ClassifyStage::declareOptions(Options& options) {
  options.add("interior_depth",
              "voxels deeper than this many 6-steps from the surface are interior",
              &interior_depth_, 2);
  options.add("search",
              "neighbour search: grid (the voxel grid's own index) or kdtree (pcl::KdTreeFLANN)",
              &search_, std::string("grid"));
}

void ClassifyStage::checkOptions() const {
  requireNonNegative("interior_depth", interior_depth_);
  if (search_ != "grid" && search_ != "kdtree")
    throw optionError("search", "must be grid or kdtree, got '" + search_ + "'");
}

Payload ClassifyStage::run(const Payload& input, FrameContext&) {
  const CloudPayload& in = std::get<CloudPayload>(input);
  CloudPayload out = in;
  out.cloud.reset(new LabelledCloud);
  if (!in.cloud || in.cloud->empty()) return out;
  VoxelClassifier classifier;
  classifier.setInputCloud(in.cloud);
  classifier.setGrid(in.grid);
  classifier.setInteriorDepth(interior_depth_);
  classifier.setSearch(search_ == "grid" ? NeighbourSearch::Grid : NeighbourSearch::KdTree);
  classifier.filter(*out.cloud);
  return out;
}

void SelectStage::declareOptions(Options& options) {
  options.add("classes", "comma-separated voxel classes to keep: surface, middle, interior",
              &classes_, std::string("middle"));
}

void SelectStage::checkOptions() const {
  try {
    parseClassList(classes_);
  } catch (const Error& e) {
    throw optionError("classes", e.what());
  }
}

Payload SelectStage::run(const Payload& input, FrameContext&) {
  const CloudPayload& in = std::get<CloudPayload>(input);
  CloudPayload out = in;
  out.cloud.reset(new LabelledCloud);
  if (!in.cloud || in.cloud->empty()) return out;
  VoxelClassSelect select;
  select.setInputCloud(in.cloud);
  select.setClassMask(parseClassList(classes_));
  select.filter(*out.cloud);
  return out;
}

}  // namespace voxcap

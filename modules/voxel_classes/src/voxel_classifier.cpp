#include "voxcap/voxel_classes/voxel_classifier.h"

#include <pcl/kdtree/kdtree_flann.h>

#include <Eigen/Core>
#include <cmath>
#include <deque>
#include <limits>

#include "voxcap/core/error.h"
#include "voxcap/core/voxel_index.h"

namespace voxcap {

std::vector<VoxelClass> VoxelClassifier::classify() {
  if (!initCompute()) throw Error("VoxelClassifier: no input cloud");
  if (!(grid_.voxelSize() > 0)) throw Error("VoxelClassifier: voxel size must be > 0");
  if (interior_depth_ < 0) throw Error("VoxelClassifier: interior depth must be >= 0");
  const std::size_t n = indices_->size();
  std::vector<std::array<int, 6>> nb(n);
  if (search_ == NeighbourSearch::Grid)
    neighboursGrid(nb);
  else
    neighboursKdTree(nb);

  // Multi-source breadth-first search from the surface: depth = 6-steps to the nearest surface
  // voxel.
  std::vector<int> depth(n, -1);
  std::deque<int> queue;
  for (std::size_t i = 0; i < n; ++i)
    for (int f = 0; f < 6; ++f)
      if (nb[i][f] < 0) {
        depth[i] = 0;
        queue.push_back(static_cast<int>(i));
        break;
      }
  while (!queue.empty()) {
    const int i = queue.front();
    queue.pop_front();
    if (depth[i] > interior_depth_) continue;  // deeper layers are all interior
    for (int f = 0; f < 6; ++f) {
      const int j = nb[i][f];
      if (j >= 0 && depth[j] < 0) {
        depth[j] = depth[i] + 1;
        queue.push_back(j);
      }
    }
  }
  std::vector<VoxelClass> classes(n);
  for (std::size_t i = 0; i < n; ++i)
    classes[i] = depth[i] == 0                                   ? VoxelClass::Surface
                 : (depth[i] > 0 && depth[i] <= interior_depth_) ? VoxelClass::Middle
                                                                 : VoxelClass::Interior;
  deinitCompute();
  return classes;
}

void VoxelClassifier::neighboursGrid(std::vector<std::array<int, 6>>& nb) const {
  const std::size_t n = indices_->size();
  if (n == 0) return;
  std::vector<Eigen::Vector3f> centres;
  centres.reserve(n);
  for (const int i : *indices_) centres.push_back((*input_)[i].getVector3fMap());
  const VoxelIndex index(centres, grid_);
  for (std::size_t s = 0; s < n; ++s)
    for (int f = 0; f < 6; ++f)
      nb[s][f] = index.voxelAt(index.slotOf(static_cast<int>(s)) + index.faces()[f]);
}

void VoxelClassifier::neighboursKdTree(std::vector<std::array<int, 6>>& nb) const {
  pcl::KdTreeFLANN<VoxelPoint> tree;
  tree.setInputCloud(input_, indices_);
  // Face neighbours are one voxel away; edge neighbours sqrt(2) voxels: search between.
  const double radius = 1.2 * grid_.voxelSize();
  pcl::Indices found;
  std::vector<float> dist2;
  // The tree answers with cloud indices; map them back to positions in the selection.
  std::vector<int> position(input_->size(), -1);
  for (std::size_t s = 0; s < indices_->size(); ++s) position[(*indices_)[s]] = static_cast<int>(s);
  const float min2 = static_cast<float>(0.25 * grid_.voxelSize() * grid_.voxelSize());
  for (std::size_t s = 0; s < indices_->size(); ++s) {
    nb[s].fill(-1);
    tree.radiusSearch((*input_)[(*indices_)[s]], radius, found, dist2);
    int f = 0;
    for (std::size_t r = 0; r < found.size() && f < 6; ++r)
      if (dist2[r] > min2) nb[s][f++] = position[found[r]];
  }
}

void VoxelClassifier::applyFilter(PointCloud& output) {
  const std::vector<VoxelClass> classes = classify();
  output.clear();
  output.reserve(classes.size());
  for (std::size_t s = 0; s < classes.size(); ++s) {
    VoxelPoint p = (*input_)[(*indices_)[s]];
    p.voxel_class = static_cast<std::uint8_t>(classes[s]);
    output.push_back(p);
  }
  output.width = static_cast<std::uint32_t>(output.size());
  output.height = 1;
  output.is_dense = true;
}

void VoxelClassifier::applyFilter(pcl::Indices& indices) {
  const std::vector<VoxelClass> classes = classify();
  indices.clear();
  removed_indices_->clear();
  for (std::size_t s = 0; s < classes.size(); ++s) {
    const bool in = (class_mask_ & classBit(classes[s])) != 0;
    if (in != negative_)
      indices.push_back((*indices_)[s]);
    else if (extract_removed_indices_)
      removed_indices_->push_back((*indices_)[s]);
  }
}

void VoxelClassSelect::applyFilter(pcl::Indices& indices) {
  indices.clear();
  removed_indices_->clear();
  for (const int i : *indices_) {
    const bool in = (class_mask_ & (1u << (*input_)[i].voxel_class)) != 0;
    if (in != negative_)
      indices.push_back(i);
    else if (extract_removed_indices_)
      removed_indices_->push_back(i);
  }
}

}  // namespace voxcap

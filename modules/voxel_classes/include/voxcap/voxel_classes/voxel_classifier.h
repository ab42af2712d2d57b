#pragma once
// Surface / middle / interior voxel classes by connectivity (paper Sec. 4, first paragraph), as a
// PCL neighbourhood filter in the manner of pcl::RadiusOutlierRemoval:
//   surface  - a voxel with at least one empty 6-neighbour;
//   interior - a voxel more than `interior_depth` 6-steps from the nearest surface voxel;
//   middle   - the rest.
// filter(cloud) gives every input point with its voxel_class set; filter(indices) gives the indices
// of the points whose class is in the class mask (all classes by default).
// Neighbours come from the carving grid (core/voxel_index.h: fast) or from a pcl::KdTreeFLANN
// radius search; both give the same classes.

#include <pcl/filters/filter_indices.h>

#include <cstdint>
#include <vector>

#include "voxcap/core/voxel_grid.h"

namespace voxcap {

enum class NeighbourSearch { Grid, KdTree };

inline unsigned classBit(VoxelClass c) { return 1u << static_cast<unsigned>(c); }
constexpr unsigned kAllClasses = 0xFFu;

class VoxelClassifier : public pcl::FilterIndices<VoxelPoint> {
 public:
  VoxelClassifier() { filter_name_ = "VoxelClassifier"; }

  // The grid the voxels were carved on (CloudPayload::grid).
  void setGrid(const VoxelGrid& grid) { grid_ = grid; }
  const VoxelGrid& getGrid() const { return grid_; }
  void setInteriorDepth(int depth) { interior_depth_ = depth; }
  int getInteriorDepth() const { return interior_depth_; }
  void setSearch(NeighbourSearch s) { search_ = s; }
  void setClassMask(unsigned mask) { class_mask_ = mask; }

  // The class of each point selected by the indices (in their order). Needs an input cloud.
  std::vector<VoxelClass> classify();

 protected:
  void applyFilter(PointCloud& output) override;
  void applyFilter(pcl::Indices& indices) override;

 private:
  // For each selected point, the positions (in the selection) of its face neighbours.
  void neighboursGrid(std::vector<std::array<int, 6>>& nb) const;
  void neighboursKdTree(std::vector<std::array<int, 6>>& nb) const;

  VoxelGrid grid_;
  int interior_depth_ = 2;
  NeighbourSearch search_ = NeighbourSearch::Grid;
  unsigned class_mask_ = kAllClasses;
};

// Keeps (or, with setNegative(true), removes) the points whose voxel_class is in the mask, for the
// stages that want only the middle or only the surface voxels.
class VoxelClassSelect : public pcl::FilterIndices<VoxelPoint> {
 public:
  VoxelClassSelect() { filter_name_ = "VoxelClassSelect"; }
  void setClassMask(unsigned mask) { class_mask_ = mask; }

 protected:
  void applyFilter(pcl::Indices& indices) override;

 private:
  unsigned class_mask_ = kAllClasses;
};

}  // namespace voxcap

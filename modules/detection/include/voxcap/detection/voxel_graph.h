#pragma once
// Geodesic distances inside a voxel set: shortest paths over its 26-neighbour adjacency graph, each
// step as long as the distance between the two voxel centres. For finding the body's extremities
// whatever its pose (extremities.h): the geodesic distance from the torso along a limb does not
// change as the limb bends.

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "voxcap/core/voxel_grid.h"

namespace voxcap {

class VoxelGraph {
 public:
  static constexpr double kUnreached = std::numeric_limits<double>::infinity();

  // The graph of `cloud`'s voxels on `grid`; throws voxcap::Error as VoxelIndex does.
  VoxelGraph(const LabelledCloud& cloud, const VoxelGrid& grid);

  std::size_t size() const { return centres_.size(); }
  const Eigen::Vector3d& centre(int voxel) const { return centres_[voxel]; }
  double voxelSize() const { return voxel_size_; }

  // Each voxel's geodesic distance (metres) from the nearest of `sources`, kUnreached past `limit`
  // or in another component. Lowers `distance` in place where a source is nearer than its value
  // (so that distances from several sources can be added one at a time); `distance` must hold
  // size() values.
  // `parent`, if given (size() values), gets each lowered voxel's previous voxel on its path (-1 at
  // a source): the path back to the sources.
  void lowerFrom(const std::vector<int>& sources, std::vector<double>& distance,
                 double limit = kUnreached, std::vector<int>* parent = nullptr) const;
  std::vector<double> distancesFrom(const std::vector<int>& sources,
                                    double limit = kUnreached) const;

  // The peaks of `value` (one per voxel) over the graph: the voxels higher than every voxel they
  // connect to without first descending by more than `min_prominence`, highest first, each with
  // its prominence (the descent needed to reach a higher peak; the highest peak's is its height
  // above the lowest voxel). A 0-dimensional persistence sweep, so no radius is involved.
  struct Peak {
    int voxel = -1;
    double prominence = 0.0;
  };
  std::vector<Peak> peaks(const std::vector<double>& value, double min_prominence) const;

  // Each voxel's depth: the fewest 26-neighbour steps to a surface voxel (one with an empty face
  // neighbour), which has depth 0.
  std::vector<int> depths() const;

 private:
  // The neighbours of voxel v: neighbour_[first_edge_[v]] to neighbour_[first_edge_[v + 1] - 1],
  // in the order of VoxelIndex::neighbours(), with the index of each one's step (into
  // step_length_) beside it. Built once, so that each search reads a voxel's neighbours from one
  // short run of memory instead of 26 reads of the index's sparse array.
  std::vector<int> first_edge_, neighbour_;
  std::vector<std::uint8_t> step_;
  std::array<double, 26> step_length_{};
  std::vector<Eigen::Vector3d> centres_;
  std::vector<bool> surface_;  // a face neighbour is empty
  double voxel_size_;
};

}  // namespace voxcap

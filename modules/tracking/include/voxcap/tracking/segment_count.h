#pragma once
// Counting voxels inside a segment's cylinder, for many candidate directions from one pivot: the
// direction-set searches of the torso (paper Sec. 4.2, torso_tracker.h) and of the limbs (ours,
// limb_search.h). The voxels are kept relative to the pivot as separate coordinate arrays with
// their squared lengths, so that a count is one branch-free loop in vector instructions.

#include <Eigen/Core>
#include <vector>

namespace voxcap {

class PivotVoxels {
 public:
  // The voxels within `reach` metres of `pivot` (all of them for a reach of 0 or less).
  PivotVoxels(const std::vector<Eigen::Vector3f>& voxels, const Eigen::Vector3f& pivot,
              float reach = 0);

  // How many lie from `lo` to `hi` metres along the unit direction `dir` and within `radius` of
  // its axis (|q|^2 - t^2 <= radius^2, t = q . dir).
  int countInside(const Eigen::Vector3f& dir, float lo, float hi, float radius) const;

  std::size_t size() const { return x_.size(); }

 private:
  std::vector<float> x_, y_, z_, squared_;
};

}  // namespace voxcap

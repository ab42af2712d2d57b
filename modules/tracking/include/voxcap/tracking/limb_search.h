#pragma once
// A robust start for the limb ICP (our extension of paper Sec. 4.3, Step 1): the direction-set
// search of Sec. 4.2 applied to a limb segment. Candidate directions spread over a cone around the
// predicted one; each is scored by the voxels inside the segment's cylinder (beyond its first
// sixth, which all candidates share); the best wins, ties going to the one nearest the prediction.
// Fast limbs (a jog's arm swing) move farther in a frame than ICP's pairing distance; this does
// not.

#include <Eigen/Core>
#include <vector>

namespace voxcap {

struct SegmentSearch {
  Eigen::Vector3d direction;
  int count = 0;
};

SegmentSearch searchSegmentDirection(const std::vector<Eigen::Vector3f>& voxels,
                                     const Eigen::Vector3d& pivot, const Eigen::Vector3d& predicted,
                                     double length, double radius, double max_angle, int samples);

// Directions spread over the cap of half-angle `max_angle` around `axis` (Fibonacci lattice), the
// axis itself first.
std::vector<Eigen::Vector3d> capDirections(const Eigen::Vector3d& axis, double max_angle,
                                           int samples);

}  // namespace voxcap

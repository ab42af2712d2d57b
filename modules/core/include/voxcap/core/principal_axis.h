#pragma once
// The principal axis of a 2D point set (PCA): the mean and the unit direction of largest spread.
// For the torso's image axis (init Step 1) and a body's horizontal left-right axis (the widest
// direction of a chest or shoulder band).

#include <Eigen/Core>
#include <vector>

namespace voxcap {

struct PrincipalAxis2d {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();  // unit; its sign is arbitrary
  // The points' mean squared distance from the mean along `axis` and across it (the covariance's
  // eigenvalues): their elongation is sqrt(along / across).
  double along = 0.0, across = 0.0;
};

// `points` must not be empty.
PrincipalAxis2d principalAxis(const std::vector<Eigen::Vector2d>& points);

}  // namespace voxcap

#pragma once
// Small rotation helpers shared by retargeting and export.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace voxcap {

// The smallest rotation turning direction a into direction b (identity when either is degenerate).
inline Eigen::Matrix3d rotationBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  if (a.norm() < 1e-12 || b.norm() < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

}  // namespace voxcap

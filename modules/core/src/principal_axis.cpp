#include "voxcap/core/principal_axis.h"

#include <Eigen/Eigenvalues>

namespace voxcap {

PrincipalAxis2d principalAxis(const std::vector<Eigen::Vector2d>& points) {
  PrincipalAxis2d out;
  for (const Eigen::Vector2d& p : points) out.mean += p;
  out.mean /= static_cast<double>(points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : points) {
    const Eigen::Vector2d d = p - out.mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(cov /
                                                             static_cast<double>(points.size()));
  out.axis = eigen.eigenvectors().col(1);
  out.along = eigen.eigenvalues()(1);
  out.across = eigen.eigenvalues()(0);
  return out;
}

}  // namespace voxcap

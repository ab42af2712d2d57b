#include "pose_refinement.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>

namespace voxcap::calib_detail {
namespace {

Rigid3d perturbed(const Rigid3d& pose, const Eigen::Matrix<double, 6, 1>& delta) {
  Rigid3d out;
  const Eigen::Vector3d w = delta.head<3>();
  const double angle = w.norm();
  const Eigen::Matrix3d dR = angle > 0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix()
                                       : Eigen::Matrix3d::Identity();
  out.rotation = dR * pose.rotation;
  out.translation = pose.translation + delta.tail<3>();
  return out;
}

double sumSquares(const std::vector<double>& r) {
  double s = 0;
  for (double x : r) s += x * x;
  return s;
}

}  // namespace

double refinePoses(std::vector<Rigid3d>& poses, const std::vector<bool>& fixed,
                   const Residuals& residuals, int iterations) {
  std::vector<int> free;
  for (std::size_t i = 0; i < poses.size(); ++i)
    if (!fixed[i]) free.push_back(static_cast<int>(i));
  std::vector<double> r0;
  residuals(poses, r0);
  double cost = sumSquares(r0);
  if (free.empty() || r0.empty()) return r0.empty() ? 0.0 : std::sqrt(cost / r0.size());
  const int n = static_cast<int>(free.size()) * 6, m = static_cast<int>(r0.size());
  double lambda = 1e-3;
  std::vector<double> r1;
  for (int it = 0; it < iterations; ++it) {
    Eigen::MatrixXd J(m, n);
    const double h = 1e-7;
    for (int k = 0; k < n; ++k) {
      std::vector<Rigid3d> p = poses;
      Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
      d[k % 6] = h;
      p[free[k / 6]] = perturbed(poses[free[k / 6]], d);
      residuals(p, r1);
      for (int i = 0; i < m; ++i) J(i, k) = (r1[i] - r0[i]) / h;
    }
    const Eigen::Map<const Eigen::VectorXd> r(r0.data(), m);
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::MatrixXd A = JtJ;
      A.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-9);
      const Eigen::VectorXd step = A.ldlt().solve(-g);
      std::vector<Rigid3d> p = poses;
      for (std::size_t f = 0; f < free.size(); ++f)
        p[free[f]] = perturbed(poses[free[f]], step.segment<6>(6 * f));
      residuals(p, r1);
      const double c = sumSquares(r1);
      if (c < cost) {
        improved = true;
        const bool converged = cost - c < 1e-12 * cost;
        poses = p;
        r0 = r1;
        cost = c;
        lambda = std::max(lambda / 3, 1e-9);
        if (converged) return std::sqrt(cost / m);
      } else {
        lambda *= 4;
      }
    }
    if (!improved) break;
  }
  return std::sqrt(cost / m);
}

Rigid3d meanPose(const std::vector<Rigid3d>& poses) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const Rigid3d& p : poses) {
    sum += p.rotation;
    t += p.translation;
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  Rigid3d out;
  out.rotation = svd.matrixU() * D * svd.matrixV().transpose();
  out.translation = t / static_cast<double>(poses.size());
  return out;
}

}  // namespace voxcap::calib_detail

#include "voxcap/tracking/torso_tracker.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "voxcap/tracking/segment_count.h"

namespace voxcap {
namespace {

// The shoulder band, whose widest direction is the torso's left: voxels from kShoulderBandTop to
// kShoulderBandBottom of the torso's length below the neck, within kShoulderBandRadius of the
// (slimmed) torso radius of its axis; its spread must be kMinBandElongation times longer across
// than deep to tell left-right from front-back.
constexpr double kShoulderBandTop = 0.03, kShoulderBandBottom = 0.14;
constexpr double kShoulderBandRadius = 2.25;
constexpr double kMinBandElongation = 1.3;

}  // namespace

std::vector<Eigen::Vector3d> discSamples(const Eigen::Vector3d& centre,
                                         const Eigen::Vector3d& normal, double radius, int n) {
  const Eigen::Vector3d a = normal.unitOrthogonal(), b = normal.normalized().cross(a);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double r = radius * std::sqrt((i + 0.5) / n);
    const double t = i * M_PI * (3.0 - std::sqrt(5.0));
    out.push_back(centre + r * (std::cos(t) * a + std::sin(t) * b));
  }
  return out;
}

TorsoFit fitTorso(const std::vector<Eigen::Vector3f>& voxels, const Eigen::Vector3d& neck,
                  const Eigen::Vector3d& prev_neck, const Eigen::Vector3d& prev_root,
                  const Eigen::Vector3d& prev_left, double L, double radius,
                  const TorsoOptions& opt) {
  TorsoFit fit;
  const Eigen::Vector3d prev_dir = (prev_root - prev_neck).normalized();
  const Eigen::Vector3d predicted = prev_root + (neck - prev_neck);
  Eigen::Vector3d best_root = predicted;
  int best = -1;
  const PivotVoxels from_neck(voxels, neck.cast<float>());
  for (const double delta : {opt.delta, opt.delta / 3}) {
    std::vector<Eigen::Vector3d> candidates =
        discSamples(best < 0 ? predicted : best_root, prev_dir, delta, opt.samples);
    candidates.push_back(best < 0 ? predicted : best_root);  // the (N+1)-th
    for (const Eigen::Vector3d& c : candidates) {
      const Eigen::Vector3d dir = (c - neck).normalized();
      const int n = from_neck.countInside(dir.cast<float>(), 0.0f, static_cast<float>(L),
                                          static_cast<float>(radius));
      if (n > best) best = n, best_root = c;
    }
  }
  fit.best_count = best;
  fit.direction = (best_root - neck).normalized();
  fit.root = neck + L * fit.direction;

  // Twist: the widest direction of the torso's cross-section, perpendicular to the new axis.
  const Eigen::Vector3d axis = fit.direction;
  Eigen::Vector3d lp = prev_left - prev_left.dot(axis) * axis;
  lp = lp.norm() > 1e-6 ? Eigen::Vector3d(lp.normalized()) : axis.unitOrthogonal();
  const Eigen::Vector3d fp = axis.cross(lp);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  int m = 0;
  // The shoulder band just below the neck: the shoulder girdle is far wider than deep, and the
  // arms pivot there rather than swing through it.
  const double r2 = kShoulderBandRadius * radius * kShoulderBandRadius * radius;
  for (const auto& pf : voxels) {
    const Eigen::Vector3d q = pf.cast<double>() - neck;
    const double t = q.dot(axis);
    if (t < kShoulderBandTop * L || t > kShoulderBandBottom * L) continue;
    const Eigen::Vector3d radial = q - t * axis;
    if (radial.squaredNorm() > r2) continue;
    const Eigen::Vector2d x(radial.dot(lp), radial.dot(fp));
    cov += x * x.transpose();
    ++m;
  }
  fit.left = lp;
  if (m > 20) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    const double ratio = eig.eigenvalues()(1) / std::max(eig.eigenvalues()(0), 1e-12);
    if (ratio > kMinBandElongation) {
      Eigen::Vector2d w = eig.eigenvectors().col(1);
      if (w.x() < 0) w = -w;
      const double angle = std::clamp(std::atan2(w.y(), w.x()), -opt.max_twist, opt.max_twist);
      fit.left = (std::cos(angle) * lp + std::sin(angle) * fp).normalized();
    }
  }
  fit.ok = best > 0;
  return fit;
}

}  // namespace voxcap

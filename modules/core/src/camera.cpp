#include "voxcap/core/camera.h"

#include <Eigen/Dense>

namespace voxcap {

Rigid3d Rigid3d::inverse() const {
  Rigid3d inv;
  inv.rotation = rotation.transpose();
  inv.translation = -(inv.rotation * translation);
  return inv;
}

Eigen::Vector3d Camera::centre() const { return cam_from_world.inverse().translation; }

bool Camera::hasDistortion() const {
  for (double d : dist)
    if (d != 0.0) return true;
  return false;
}

Eigen::Vector2d Camera::distortNormalized(const Eigen::Vector2d& xn) const {
  const double k1 = dist[0], k2 = dist[1], p1 = dist[2], p2 = dist[3], k3 = dist[4];
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  return {xd, yd};
}

std::optional<Eigen::Vector2d> Camera::projectFromCamera(const Eigen::Vector3d& x_cam) const {
  if (x_cam.z() <= 0.0) return std::nullopt;
  const Eigen::Vector2d xd = distortNormalized(x_cam.head<2>() / x_cam.z());
  return Eigen::Vector2d(K(0, 0) * xd.x() + K(0, 1) * xd.y() + K(0, 2), K(1, 1) * xd.y() + K(1, 2));
}

Eigen::Vector2d Camera::undistortPixel(const Eigen::Vector2d& pixel) const {
  const double fx = K(0, 0), fy = K(1, 1), cx = K(0, 2), cy = K(1, 2), skew = K(0, 1);
  const double yd = (pixel.y() - cy) / fy;
  const double xd = (pixel.x() - cx - skew * yd) / fx;
  if (!hasDistortion()) return {xd, yd};
  // Newton iterations on distort(x) = xd, with a numeric Jacobian; converges in a few steps for
  // the moderate distortion of real lenses (cv::undistortPoints uses fixed-point iterations).
  Eigen::Vector2d x(xd, yd);
  const Eigen::Vector2d target(xd, yd);
  for (int it = 0; it < 20; ++it) {
    const Eigen::Vector2d f = distortNormalized(x) - target;
    if (f.squaredNorm() < 1e-24) break;
    const double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (distortNormalized(x + Eigen::Vector2d(h, 0)) - distortNormalized(x)) / h;
    J.col(1) = (distortNormalized(x + Eigen::Vector2d(0, h)) - distortNormalized(x)) / h;
    x -= J.partialPivLu().solve(f);
  }
  return x;
}

Ray Camera::ray(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d xn = undistortPixel(pixel);
  const Eigen::Matrix3d world_from_cam_rot = cam_from_world.rotation.transpose();
  Ray r;
  r.origin = centre();
  r.direction = (world_from_cam_rot * Eigen::Vector3d(xn.x(), xn.y(), 1.0)).normalized();
  return r;
}

Camera Camera::lookAt(const std::string& name, const Eigen::Vector3d& position,
                      const Eigen::Vector3d& target, double focal_px, int width, int height) {
  Camera cam;
  cam.name = name;
  cam.width = width;
  cam.height = height;
  cam.K << focal_px, 0, width / 2.0, 0, focal_px, height / 2.0, 0, 0, 1;
  const Eigen::Vector3d z = (target - position).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  cam.cam_from_world.rotation.row(0) = x;
  cam.cam_from_world.rotation.row(1) = y;
  cam.cam_from_world.rotation.row(2) = z;
  cam.cam_from_world.translation = -cam.cam_from_world.rotation * position;
  return cam;
}

int Rig::cameraIndex(const std::string& name) const {
  for (size_t i = 0; i < cameras.size(); ++i)
    if (cameras[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace voxcap

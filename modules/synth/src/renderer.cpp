#include "voxcap/synth/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace voxcap {

BodyRenderer::BodyRenderer(const Camera& camera) : camera_(camera), origin_(camera.centre()) {
  rays_.resize(static_cast<std::size_t>(camera.width) * camera.height);
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x)
      rays_[static_cast<std::size_t>(y) * camera.width + x] =
          camera.ray({static_cast<double>(x), static_cast<double>(y)}).direction.cast<float>();
}

void BodyRenderer::render(const std::vector<Ellipsoid>& body, cv::Mat& mask, cv::Mat* labels,
                          cv::Mat* shade, const Eigen::Vector3d& light) const {
  const int w = camera_.width, h = camera_.height;
  mask.create(h, w, CV_8UC1);
  mask.setTo(0);
  if (labels) labels->create(h, w, CV_8UC1), labels->setTo(0);
  if (shade) shade->create(h, w, CV_32FC1), shade->setTo(0);
  std::vector<float> depth;
  const bool need_depth = labels || shade;
  if (need_depth) depth.assign(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::max());

  for (const Ellipsoid& e : body) {
    // Image rectangle of the ellipsoid's bounding box, enlarged for safety.
    double x0 = w, y0 = h, x1 = -1, y1 = -1;
    bool behind = false;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner =
          e.centre + e.axes * Eigen::Vector3d(c & 1 ? e.radii.x() : -e.radii.x(),
                                              c & 2 ? e.radii.y() : -e.radii.y(),
                                              c & 4 ? e.radii.z() : -e.radii.z());
      const auto p = camera_.project(corner);
      if (!p) {
        behind = true;
        break;
      }
      x0 = std::min(x0, p->x()), y0 = std::min(y0, p->y()), x1 = std::max(x1, p->x()),
      y1 = std::max(y1, p->y());
    }
    if (behind) x0 = 0, y0 = 0, x1 = w - 1, y1 = h - 1;
    const double mx = 0.1 * (x1 - x0) + 2, my = 0.1 * (y1 - y0) + 2;
    const int ix0 = std::max(0, static_cast<int>(std::floor(x0 - mx))),
              iy0 = std::max(0, static_cast<int>(std::floor(y0 - my)));
    const int ix1 = std::min(w - 1, static_cast<int>(std::ceil(x1 + mx))),
              iy1 = std::min(h - 1, static_cast<int>(std::ceil(y1 + my)));
    if (ix0 > ix1 || iy0 > iy1) continue;

    // In the ellipsoid's unit-sphere coordinates: q + t * M d.
    const Eigen::Matrix3d M = e.radii.cwiseInverse().asDiagonal() * e.axes.transpose();
    const Eigen::Vector3f q = (M * (origin_ - e.centre)).cast<float>();
    const Eigen::Matrix3f Mf = M.cast<float>();
    const float qq = q.squaredNorm() - 1.0f;
    for (int y = iy0; y <= iy1; ++y) {
      uchar* mrow = mask.ptr<uchar>(y);
      for (int x = ix0; x <= ix1; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        const Eigen::Vector3f d = Mf * rays_[i];
        const float a = d.squaredNorm(), b = q.dot(d);
        const float disc = b * b - a * qq;
        if (disc < 0) continue;
        const float t = (-b - std::sqrt(disc)) / a;
        if (t <= 0) continue;
        mrow[x] = 255;
        if (!need_depth || t >= depth[i]) continue;
        depth[i] = t;
        if (labels) labels->at<uchar>(y, x) = static_cast<uchar>(idx(e.part));
        if (shade) {
          const Eigen::Vector3f local = q + t * d;  // on the unit sphere
          const Eigen::Vector3d n = (M.transpose() * local.cast<double>()).normalized();
          shade->at<float>(y, x) = static_cast<float>(std::max(0.0, n.dot(light.normalized())));
        }
      }
    }
  }
}

}  // namespace voxcap

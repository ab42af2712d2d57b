#include "voxcap/synth/mesh_renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace voxcap {

void MeshRenderer::render(const TriangleMesh& mesh, cv::Mat& mask, cv::Mat* labels, cv::Mat* shade,
                          const Eigen::Vector3d& light) const {
  const int w = camera_.width, h = camera_.height;
  mask.create(h, w, CV_8UC1);
  mask.setTo(0);
  if (labels) labels->create(h, w, CV_8UC1), labels->setTo(0);
  if (shade) shade->create(h, w, CV_32FC1), shade->setTo(0);
  const bool need_depth = labels || shade;
  std::vector<float>& depth = depth_;
  if (need_depth) depth.assign(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::max());

  // Every vertex once: its pixel (distorted) and its depth; depth <= 0 marks "behind the camera".
  const std::size_t n = mesh.vertices.size();
  std::vector<Eigen::Vector2d>& pixel = pixel_;
  std::vector<double>& z = z_;
  pixel.resize(n);
  z.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    z[v] = camera_.toCamera(mesh.vertices[v]).z();
    if (z[v] <= 0) continue;
    pixel[v] = *camera_.project(mesh.vertices[v]);
  }
  const Eigen::Vector3d l = light.normalized();

  for (const auto& t : mesh.triangles) {
    if (z[t[0]] <= 0 || z[t[1]] <= 0 || z[t[2]] <= 0) continue;
    const Eigen::Vector2d &a = pixel[t[0]], &b = pixel[t[1]], &c = pixel[t[2]];
    const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (std::abs(area) < 1e-12) continue;
    // Pixel centres (x, y) inside the triangle's box.
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(w - 1, static_cast<int>(std::floor(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(h - 1, static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()}))));
    if (x0 > x1 || y0 > y1) continue;
    float face_shade = 0;
    if (shade) {
      const Eigen::Vector3d nrm = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                                      .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                                      .normalized();
      face_shade = static_cast<float>(std::abs(nrm.dot(l)));
    }
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d p(x, y);
        // Barycentric coordinates by signed areas, for either winding.
        const double wa = ((b - p).x() * (c - p).y() - (b - p).y() * (c - p).x()) / area;
        const double wb = ((c - p).x() * (a - p).y() - (c - p).y() * (a - p).x()) / area;
        const double wc = 1.0 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        mask.at<uchar>(y, x) = 255;
        if (!need_depth) continue;
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        const float d = static_cast<float>(wa * z[t[0]] + wb * z[t[1]] + wc * z[t[2]]);
        if (d >= depth[i]) continue;
        depth[i] = d;
        if (labels) {
          const int nearest = wa >= wb && wa >= wc ? t[0] : (wb >= wc ? t[1] : t[2]);
          labels->at<uchar>(y, x) = static_cast<uchar>(idx(mesh.vertex_part[nearest]));
        }
        if (shade) shade->at<float>(y, x) = face_shade;
      }
    }
  }
}

}  // namespace voxcap

#pragma once
// Renders a triangle mesh into one camera by projecting its vertices through the full camera model
// (lens distortion included) and filling the projected triangles with a depth test. For meshes of
// small triangles (the MakeHuman skin) the straight image edges are well within a pixel of the
// distorted ones. Gives the silhouette, the body-part label of the nearest surface and a shading
// value, as BodyRenderer does for the ellipsoid body.

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/camera.h"

namespace voxcap {

struct TriangleMesh {
  const std::vector<Eigen::Vector3d>& vertices;  // world
  const std::vector<std::array<int, 3>>& triangles;
  const std::vector<BodyPart>& vertex_part;
};

class MeshRenderer {
 public:
  explicit MeshRenderer(const Camera& camera) : camera_(camera) {}
  const Camera& camera() const { return camera_; }

  // mask: CV_8UC1 0/255; labels (optional): CV_8UC1 BodyPart ids; shade (optional): CV_32FC1 |cos|
  // between the face normal and `light` (0 where no body).
  void render(const TriangleMesh& mesh, cv::Mat& mask, cv::Mat* labels = nullptr,
              cv::Mat* shade = nullptr,
              const Eigen::Vector3d& light = Eigen::Vector3d(0.3, -0.4, 0.86)) const;

 private:
  Camera camera_;
  // Scratch buffers kept between calls (per-call allocations of this size made the heap trim and
  // refault every frame).
  mutable std::vector<Eigen::Vector2d> pixel_;
  mutable std::vector<double> z_;
  mutable std::vector<float> depth_;
};

}  // namespace voxcap

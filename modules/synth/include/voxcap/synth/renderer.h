#pragma once
// Renders a body of ellipsoids into one camera by ray casting through every pixel centre, with the
// camera's lens distortion (rays are the camera model's own, computed once per camera). Gives the
// silhouette, the body-part label of the nearest surface and a shading value for colour frames.

#include <opencv2/core.hpp>
#include <vector>

#include "voxcap/core/camera.h"
#include "voxcap/synth/procedural_body.h"

namespace voxcap {

class BodyRenderer {
 public:
  explicit BodyRenderer(const Camera& camera);
  const Camera& camera() const { return camera_; }

  // mask: CV_8UC1 0/255; labels (optional): CV_8UC1 BodyPart ids; shade (optional): CV_32FC1 cosine
  // between the surface normal and `light` (0 where no body), for colour frames.
  void render(const std::vector<Ellipsoid>& body, cv::Mat& mask, cv::Mat* labels = nullptr,
              cv::Mat* shade = nullptr,
              const Eigen::Vector3d& light = Eigen::Vector3d(0.3, -0.4, 0.86)) const;

 private:
  Camera camera_;
  Eigen::Vector3d origin_;
  std::vector<Eigen::Vector3f> rays_;  // unit world directions, row-major
};

}  // namespace voxcap

#pragma once
// A calibrated pinhole camera with OpenCV / Bouguet distortion, and a rig of them.
//
// Convention (COLMAP style, written once here): the extrinsics map world to camera,
//     x_cam = R * x_world + t          (cam_from_world)
// World frame: right-handed, Z up, floor at z = 0, metres.
// Pixels, as the dataset spec (OpenCV's pinhole model) has them: pixel (i, j) is centred at (i, j)
// and covers [i - 0.5, i + 0.5) x [j - 0.5, j + 0.5); a projection falls in the pixel nearest it
// (Camera::pixelOf). The carver's look-up table, the renderers, the silhouette rays, the overlays
// and the calibrator all follow this.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace voxcap {

// Rigid transform x_b = rotation * x_a + translation, named "b_from_a" where it is stored.
struct Rigid3d {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const { return rotation * x + translation; }
  Rigid3d inverse() const;
};

// A viewing ray in world coordinates: points origin + s * direction, s >= 0, |direction| = 1.
struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;
};

struct Camera {
  std::string name;
  int width = 0;
  int height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  // Distortion coefficients in OpenCV order [k1 k2 p1 p2 k3].
  std::array<double, 5> dist{{0, 0, 0, 0, 0}};
  Rigid3d cam_from_world;

  // Camera centre in world coordinates.
  Eigen::Vector3d centre() const;
  // Point in camera coordinates.
  Eigen::Vector3d toCamera(const Eigen::Vector3d& x_world) const {
    return cam_from_world * x_world;
  }
  // Pixel (with distortion) of a world point; std::nullopt when it lies behind the camera (z <= 0).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& x_world) const {
    return projectFromCamera(toCamera(x_world));
  }
  // The same for a point given in camera coordinates.
  std::optional<Eigen::Vector2d> projectFromCamera(const Eigen::Vector3d& x_cam) const;
  // Apply lens distortion to normalised image coordinates (x/z, y/z).
  Eigen::Vector2d distortNormalized(const Eigen::Vector2d& xn) const;
  // Invert distortion (iterative, as cv::undistortPoints) for a pixel: normalised coordinates.
  Eigen::Vector2d undistortPixel(const Eigen::Vector2d& pixel) const;
  // The world ray through a pixel centre.
  Ray ray(const Eigen::Vector2d& pixel) const;
  // The pixel a projection `p` falls in: the nearest pixel centre, floor(p + 0.5).
  static Eigen::Vector2i pixelOf(const Eigen::Vector2d& p) {
    return Eigen::Vector2i(static_cast<int>(std::floor(p.x() + 0.5)),
                           static_cast<int>(std::floor(p.y() + 0.5)));
  }
  // Whether projection `p` falls in a pixel of the image.
  bool inImage(const Eigen::Vector2d& p) const {
    return p.x() >= -0.5 && p.y() >= -0.5 && p.x() < width - 0.5 && p.y() < height - 0.5;
  }
  bool hasDistortion() const;

  // A distortion-free camera at `position` looking at `target` with world Z up in the image
  // (x right, y down, z forward), principal point at the image centre.
  static Camera lookAt(const std::string& name, const Eigen::Vector3d& position,
                       const Eigen::Vector3d& target, double focal_px, int width, int height);
};

// An axis-aligned box in world coordinates (metres).
struct Box3d {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool valid() const { return (max.array() > min.array()).all(); }
};

// The cameras of a capture, and the sequence facts stored with them in rig.yaml.
struct Rig {
  std::vector<Camera> cameras;
  double fps = 60.0;
  int frame_count = 0;
  std::optional<Box3d> volume;           // capture volume to carve, if the rig file gives one
  std::optional<double> subject_height;  // metres

  int cameraIndex(const std::string& name) const;  // -1 if absent
};

}  // namespace voxcap

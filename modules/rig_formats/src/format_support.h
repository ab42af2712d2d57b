#pragma once
// What every calibration-format reader and writer of this module shares: rotations as Rodrigues
// vectors, and the checks a camera must pass whichever file it came from.

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>

#include "voxcap/core/camera.h"
#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"

namespace voxcap::formatSupport {

// The rotation of a Rodrigues vector (axis times angle, as cv::Rodrigues).
inline Eigen::Matrix3d rotationFromRodrigues(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

inline Eigen::Vector3d rodriguesFromRotation(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// "4 or 5" for messages.
inline std::string listOf(std::initializer_list<size_t> n) {
  std::string s;
  size_t i = 0;
  for (size_t v : n) s += (i++ == 0 ? "" : (i == n.size() ? " or " : ", ")) + std::to_string(v);
  return s;
}

// K with positive focal lengths and the last row (0 0 1), a proper rotation, a positive size;
// `where` ("<file>: camera 'C1'") starts the message.
inline void checkCamera(const Camera& cam, const std::string& where) {
  if (cam.width <= 0 || cam.height <= 0)
    throw Error(where + ": the image size must be positive, got " + std::to_string(cam.width) +
                "x" + std::to_string(cam.height));
  if (!(cam.K(0, 0) > 0) || !(cam.K(1, 1) > 0))
    throw Error(where + ": the camera matrix must have positive focal lengths");
  if (cam.K(1, 0) != 0 || cam.K(2, 0) != 0 || cam.K(2, 1) != 0 || cam.K(2, 2) != 1)
    throw Error(where + ": the camera matrix must be upper triangular with K(2,2) = 1");
  if (!cam.K.allFinite() || !cam.cam_from_world.rotation.allFinite() ||
      !cam.cam_from_world.translation.allFinite())
    throw Error(where + ": the calibration contains NaN or Inf");
  const Eigen::Matrix3d& R = cam.cam_from_world.rotation;
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (ortho > 1e-6)
    throw Error(where +
                ": the rotation is not orthonormal (|R^T R - I| = " + std::to_string(ortho) + ")");
  if (R.determinant() < 0) throw Error(where + ": the rotation is a reflection (det R = -1)");
}

inline void checkUniqueNames(const Rig& rig, const std::string& path) {
  for (size_t i = 0; i < rig.cameras.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (rig.cameras[i].name == rig.cameras[j].name)
        throw fileError(path, "camera name '" + rig.cameras[i].name + "' appears twice");
}

// The image size a format that stores none implies: the principal point at the image's centre,
// (width - 1) / 2 in OpenCV's pixel convention.
inline void sizeFromPrincipalPoint(Camera& cam) {
  cam.width = static_cast<int>(std::lround(2 * cam.K(0, 2) + 1));
  cam.height = static_cast<int>(std::lround(2 * cam.K(1, 2) + 1));
}

inline std::string readText(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw fileError(path, "file not found or not readable");
  std::fclose(f);
  return readTextFile(path, "cannot be read");
}

}  // namespace voxcap::formatSupport

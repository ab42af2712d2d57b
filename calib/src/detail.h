#pragma once
// Small helpers shared by the calibration sources (private to calib).

#include <opencv2/core.hpp>
#include <vector>

#include "voxcap/calib/board.h"
#include "voxcap/core/camera.h"

namespace voxcap::calib_detail {

// a_from_c = a_from_b * b_from_c.
inline Rigid3d compose(const Rigid3d& a_from_b, const Rigid3d& b_from_c) {
  return {a_from_b.rotation * b_from_c.rotation,
          a_from_b.rotation * b_from_c.translation + a_from_b.translation};
}

// Appends the reprojection residuals (x, y; pixels) of a board's seen corners in a camera: the
// object points through world_from_board and the camera, against the corners (OpenCV's pixel
// convention, voxcap's too: core/camera.h). A point behind the camera adds 1e3.
inline void appendResiduals(const Camera& cam, const Rigid3d& world_from_board,
                            const std::vector<cv::Point2f>& corners,
                            const std::vector<cv::Point3f>& object, std::vector<double>& out) {
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (!cornerSeen(corners[i])) continue;
    const auto p =
        cam.project(world_from_board * Eigen::Vector3d(object[i].x, object[i].y, object[i].z));
    out.push_back(p ? p->x() - corners[i].x : 1e3);
    out.push_back(p ? p->y() - corners[i].y : 1e3);
  }
}

}  // namespace voxcap::calib_detail

#pragma once
// Small helpers shared by the calibration sources (private to calib).

#include "voxcap/core/camera.h"

namespace voxcap::calib_detail {

// a_from_c = a_from_b * b_from_c.
inline Rigid3d compose(const Rigid3d& a_from_b, const Rigid3d& b_from_c) {
  return {a_from_b.rotation * b_from_c.rotation, a_from_b.rotation * b_from_c.translation + a_from_b.translation};
}

}  // namespace voxcap::calib_detail

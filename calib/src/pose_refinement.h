#pragma once
// Levenberg-Marquardt over a set of rigid poses (private to calib): each pose moves by a small
// rotation (applied on the left) and a translation; residuals come from a callback. Numeric
// Jacobian, dense normal equations: fine for the tens of poses of a camera rig and its board views.

#include <functional>
#include <vector>

#include "voxcap/core/camera.h"

namespace voxcap::calib_detail {

using Residuals =
    std::function<void(const std::vector<Rigid3d>& poses, std::vector<double>& residuals)>;

// Refines `poses` where !fixed[i]; returns the final RMS of the residuals.
double refinePoses(std::vector<Rigid3d>& poses, const std::vector<bool>& fixed,
                   const Residuals& residuals, int iterations = 30);

// Mean of rigid transforms (rotations by the chordal L2 mean, translations by the mean).
Rigid3d meanPose(const std::vector<Rigid3d>& poses);

}  // namespace voxcap::calib_detail

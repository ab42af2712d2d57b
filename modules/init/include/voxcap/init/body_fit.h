#pragma once
// The initial pose fitted to the frame's voxels (ours, after paper Sec. 3.3): the skeleton from the
// labelled voxels places joints from junction voxels and prior lengths, several centimetres off; the
// articulated fit (voxcap/fitting/articulated_fit.h) then moves the whole model and every segment
// until model and voxels agree both ways. First the shoulders and hips are squared to the torso
// axis (the fit carries them rigidly with the torso), along the chest's left-right axis if given. Bone lengths are kept: fitting them too was
// tried and made the start worse (docs/method.md): where a knee or elbow lies along a limb is
// next to invisible to a cylinder model at 2 cm voxels.

#include <optional>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/camera.h"
#include "voxcap/core/voxel_point.h"

namespace voxcap {

struct BodyFitOptions {
  int iterations = 15;
  Box3d volume;  // the carved volume, if known (articulated_fit.h)
  // The subject's left-right axis (unit, horizontal, sign free), if known (chestAcross, pose3d.h):
  // the shoulders and hips are squared to it rather than to their own line.
  std::optional<Eigen::Vector3d> across;
};

// Refines `pose` (and the model's cylinder lengths, for the squared shoulders and hips) in place;
// false (nothing changed) when the cloud is too small to fit.
// `rays`: the frame's silhouette rays (silhouette_rays.h), for the fit's silhouette term.
bool fitBodyToVoxels(const LabelledCloud& cloud, double voxel_size, Skeleton& pose, BodyModel& model,
                     const BodyFitOptions& options = {}, const std::vector<Ray>& rays = {});

// `pose` with the bone lengths of `lengths` (every bone keeps its direction; the root stays), for a
// re-initialisation that keeps the subject's skeleton found at the first one.
Skeleton withBoneLengths(const Skeleton& pose, const Skeleton& lengths);

}  // namespace voxcap

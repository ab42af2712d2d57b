#pragma once
// The initial pose fitted to the frame's voxels (ours, after paper Sec. 3.3): the skeleton from the
// labelled voxels places joints from junction voxels and prior lengths, several centimetres off;
// the articulated fit (voxcap/fitting/articulated_fit.h) then moves the whole model and every
// segment until model and voxels agree both ways. First the shoulders and hips are squared to the
// torso axis (the fit carries them rigidly with the torso), along the subject's left-right axis if
// given (InitResult::across), else along their own line. Bone lengths are kept, but for the arms'
// and the torso's when the height is given (BodyFitOptions::height): fitting every length as a
// parameter was tried and made the start worse (docs/method.md): where a knee or elbow lies along
// a limb is next to invisible to a cylinder model at 2 cm voxels; where the hand ends is not.

#include <optional>
#include <string>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/camera.h"
#include "voxcap/core/voxel_grid.h"

namespace voxcap {

struct BodyFitOptions {
  int iterations = 15;
  Box3d volume;  // the carved volume, if known (articulated_fit.h); its floor holds the legs up
  // The fit's voxel reach a (articulated_fit.h), metres. Shorter than tracking's: started from the
  // labelled voxels a limb is near its own, and a long reach lets the visual hull's phantom volume
  // between the legs pull the knees to it (docs/method.md, "Body fit").
  double voxel_reach = 0.03;
  // The subject's height (metres), if the arms' and the torso's lengths are to be measured: the
  // voxels past each wrist give the hand's tip and so the arm's length, and the fit also tries the
  // neck lowered (kNeckDrops, body_fit.cpp). 0 (re-initialisations keep the subject's lengths):
  // kept.
  double height = 0;
  // The subject's left-right axis (unit, horizontal, sign free), if known (InitResult::across:
  // across the feet, else the chest): the shoulders and hips are squared to it rather than to their
  // own line.
  std::optional<Eigen::Vector3d> across;
  // False: the shoulders and hips are fitted as the pose has them, not squared first (a start known
  // to be right: init.silhouette's fit_from).
  bool square_torso = true;
};

// Refines `pose` (and the model's cylinder lengths, for the squared shoulders and hips) in place,
// on the cloud's largest 26-connected component (carving/components.h); false (nothing changed)
// when that is too small to fit.
// `rays`: the frame's silhouette rays (silhouette_rays.h), for the fit's silhouette term.
bool fitBodyToVoxels(const LabelledCloud& cloud, const VoxelGrid& grid, Skeleton& pose,
                     BodyModel& model, const BodyFitOptions& options = {},
                     const std::vector<Ray>& rays = {});

// How well the legs fit the other way round: `pose` with its two knees and ankles exchanged (each
// thigh then from its own hip to the other leg's knee), fitted to the voxels again as `pose` itself
// is, its cost over `pose`'s. Under 1 when the voxels agree better with the legs' sides swapped;
// 1 when either fit fails. `pose` and `model` as fitBodyToVoxels left them.
double legsSwappedCostRatio(const LabelledCloud& cloud, const VoxelGrid& grid, const Skeleton& pose,
                            const BodyModel& model, const BodyFitOptions& options = {},
                            const std::vector<Ray>& rays = {});
}  // namespace voxcap

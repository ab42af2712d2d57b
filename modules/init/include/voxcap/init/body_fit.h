#pragma once
// The initial pose fitted to the frame's voxels (ours, after paper Sec. 3.3): the skeleton from the
// labelled voxels places joints from junction voxels and prior lengths, several centimetres off; the
// articulated fit (voxcap/fitting/articulated_fit.h) then moves the whole model and every segment
// until model and voxels agree both ways. First the shoulders and hips are squared to the torso
// axis (the fit carries them rigidly with the torso), along the subject's left-right axis if given
// (InitResult::across), else along their own line. Bone lengths are kept, but for the arms' and
// the torso's when the height is given (BodyFitOptions::height): fitting every length as a
// parameter was tried and made the start worse (docs/method.md): where a knee or elbow lies along
// a limb is next to invisible to a cylinder model at 2 cm voxels; where the hand ends is not.

#include <optional>
#include <string>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/camera.h"
#include "voxcap/core/voxel_point.h"

namespace voxcap {

struct BodyFitOptions {
  int iterations = 15;
  Box3d volume;  // the carved volume, if known (articulated_fit.h); its floor holds the legs up
  // The fit's voxel reach a (articulated_fit.h), metres. Tracking's 10 cm let the visual hull's
  // phantom volume pull limbs to it: with the legs apart, the he4 rig's diagonal cameras carve two
  // phantom legs in front of and behind the real ones, which drew the knees 5 cm inwards. Started
  // from the labelled voxels, a limb is near its own voxels and needs no long reach (init alone,
  // docs/method.md: MakeHuman gestures 71.7 -> 62.8 mm, combo 57.0 -> 51.7, procedural gestures
  // 30.7 -> 25.5, combo 35.3 -> 30.3; 2 cm was no better, 5 cm half as good).
  double voxel_reach = 0.03;
  // The subject's height (metres), if the arms' lengths are to be measured: after a first fit, the
  // voxels past each wrist along its forearm give the hand's tip, and the arm is that reach less a
  // hand; then the fit runs again (init alone, docs/method.md: MakeHuman gestures 59.1 -> 50.0 mm,
  // combo 50.4 -> 44.5, CMU 07_01 65.0 -> 57.7, procedural gestures 25.4 -> 22.9). The junctions
  // placed the elbows by the 2D skeleton's prior proportions, so the upper arm's length was the
  // prior's. With the height the torso's length is measured too: the fit also runs with the neck
  // lowered, and takes that when it explains the voxels clearly better (a short torso and long neck,
  // CMU 12_03: init alone 55.3 -> 45.7 mm; body_fit.cpp, kNeckDrops).
  // 0 (re-initialisations, which keep the subject's lengths): lengths kept.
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
bool fitBodyToVoxels(const LabelledCloud& cloud, double voxel_size, Skeleton& pose, BodyModel& model,
                     const BodyFitOptions& options = {}, const std::vector<Ray>& rays = {});

// How well the legs fit the other way round: `pose` with its two knees and ankles exchanged (each
// thigh then from its own hip to the other leg's knee), fitted to the voxels again as `pose` itself
// is, its cost over `pose`'s. Under 1 when the voxels agree better with the legs' sides swapped;
// 1 when either fit fails. `pose` and `model` as fitBodyToVoxels left them.
double legsSwappedCostRatio(const LabelledCloud& cloud, double voxel_size, const Skeleton& pose, const BodyModel& model,
                             const BodyFitOptions& options = {}, const std::vector<Ray>& rays = {});
// Why a fitted pose's legs cannot be trusted to have their sides right, or empty: they fit the
// voxels clearly better the other way round (legsSwappedCostRatio under kMinLegsSwappedCost,
// body_fit.cpp). For the initialisation's fitted poses, after fittedPoseProblem (pose3d.h).
std::string legsSwappedProblem(const LabelledCloud& cloud, double voxel_size, const Skeleton& pose, const BodyModel& model,
                               const BodyFitOptions& options = {}, const std::vector<Ray>& rays = {});
// Why a pose fitBodyToVoxels left is refused as an initial pose, or empty: fittedPoseProblem
// (pose3d.h, `height` the subject's), then legsSwappedProblem. init.silhouette and tracking's
// re-initialisations ask it of their fitted poses.
std::string fittedBodyProblem(const LabelledCloud& cloud, double voxel_size, const Skeleton& pose, const BodyModel& model,
                              double height, const BodyFitOptions& options = {}, const std::vector<Ray>& rays = {});

// `pose` with the bone lengths of `lengths` (every bone keeps its direction; the root stays), for a
// re-initialisation that keeps the subject's skeleton found at the first one.
Skeleton withBoneLengths(const Skeleton& pose, const Skeleton& lengths);

}  // namespace voxcap

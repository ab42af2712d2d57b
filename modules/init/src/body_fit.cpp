#include "voxcap/init/body_fit.h"

#include <algorithm>
#include <cmath>

#include "voxcap/carving/components.h"
#include "voxcap/fitting/articulated_fit.h"
#include "voxcap/fitting/distance_field.h"
#include "voxcap/init/pose3d.h"

namespace voxcap {
namespace {

// The arms measured from the hands (armsFromHandTips): how far the hand reaches past the wrist, and
// the upper arm's share of the arm (measured values: docs/method.md, "Arm lengths").
constexpr double kHandPastWrist = 0.108;  // fraction of the height
constexpr double kUpperArmShare = 0.535;
constexpr double kMinHandReach = 0.03, kMaxHandReach = 0.15;  // fractions of the height

// The torso's length and the neck's, by the fit (ours). The start hangs the neck a prior
// head-to-neck length below the head, far off for a subject with a short torso and a long neck. So
// the fit also runs with the neck lowered down the torso's axis by each of kNeckDrops (fractions of
// the height; head, shoulders and pelvis kept), and takes the best when its cost is under
// kNeckDropGain times the start's: a lower neck costs a little less whatever the truth, so a margin
// is needed. The first drop is a probe: the others run only where it cost under kNeckProbeGain
// times the start's, since each fit is a fifth of the initialisation's time (docs/method.md,
// "Neck drops").
constexpr double kNeckDrops[] = {0.06, 0.03, 0.09, 0.12};
constexpr double kNeckDropGain = 0.9, kNeckProbeGain = 0.95;

// `pose` with its neck moved `drop` metres down the torso's axis, nothing else.
Skeleton withNeckLowered(const Skeleton& pose, double drop) {
  Skeleton out = pose;
  out.set(Joint::Neck,
          pose[Joint::Neck] - drop * (pose[Joint::Neck] - pose[Joint::Pelvis]).normalized());
  return out;
}

bool descendsFrom(Joint j, Joint ancestor) {
  for (Joint k = j; k != Joint::Pelvis; k = jointParent(k))
    if (k == ancestor) return true;
  return false;
}

// Shoulders and hips made symmetric about the neck and the pelvis along one left direction (the
// given axis when near their own lines, else those lines) perpendicular to the torso axis (keeping
// their widths and how far below the neck the shoulders sit), each arm and leg moved with its
// joint: the fit carries them rigidly with the torso, so a tilt or turn the junction voxels left in
// them would stay for good.
void squareTorso(Skeleton& pose, const std::optional<Eigen::Vector3d>& across) {
  const Eigen::Vector3d up = (pose[Joint::Neck] - pose[Joint::Pelvis]).normalized();
  Eigen::Vector3d left = torsoLeft(pose);
  // The given axis (the feet's, or the chest's where Initializer::run found it near this line),
  // pointing to the pose's own left.
  if (across && across->allFinite()) {
    left = across->dot(left) < 0 ? Eigen::Vector3d(-*across) : *across;
    left = (left - left.dot(up) * up).normalized();
  }
  if (!left.allFinite()) return;
  for (const auto& [l, r, centre] :
       {std::make_tuple(Joint::LShoulder, Joint::RShoulder, Joint::Neck),
        std::make_tuple(Joint::LHip, Joint::RHip, Joint::Pelvis)}) {
    const double half = 0.5 * (pose[l] - pose[r]).norm();
    const double along = (0.5 * (pose[l] + pose[r]) - pose[centre]).dot(up);
    for (const auto& [joint, side] : {std::make_pair(l, 1.0), std::make_pair(r, -1.0)}) {
      const Eigen::Vector3d shift = pose[centre] + along * up + side * half * left - pose[joint];
      for (int k = 0; k < kNumJoints; ++k)
        if (descendsFrom(static_cast<Joint>(k), joint)) pose.position[k] += shift;
    }
  }
}

// How far the voxels reach past a fitted wrist along its forearm (metres): the hand's tip. None
// when they end at the wrist (no hand seen) or go on past kMaxHandReach (a hand on the thigh or the
// torso).
std::optional<double> handReach(const DistanceField& field, const Skeleton& pose, Joint elbow,
                                Joint wrist, double height) {
  const Eigen::Vector3d along = (pose[wrist] - pose[elbow]).normalized();
  if (!along.allFinite()) return std::nullopt;
  constexpr double kStep = 0.005, kOffVoxels = 0.02;
  for (double s = 0.0; s <= kMaxHandReach * height; s += kStep)
    if (field.distance(pose[wrist] + s * along) > kOffVoxels) {
      if (s < kMinHandReach * height) return std::nullopt;
      return s;
    }
  return std::nullopt;
}

// The arms' lengths measured from the hands' tips (ours): shoulder to tip along the fitted arm,
// less a hand (kHandPastWrist), is the arm, shared between upper arm and forearm in kUpperArmShare
// and kept within the anthropometric ranges; both arms alike. False (nothing changed) when neither
// hand's tip is seen.
bool armsFromHandTips(const DistanceField& field, double height, Skeleton& pose) {
  double sum = 0;
  int n = 0;
  for (int c = 0; c < 2; ++c) {
    const LimbChain& arm = kLimbChains[c];
    if (const auto reach = handReach(field, pose, arm.b, arm.c, height)) {
      sum += pose.boneLength(arm.b) + pose.boneLength(arm.c) + *reach - kHandPastWrist * height;
      ++n;
    }
  }
  if (n == 0) return false;
  const double arm = sum / n;
  const auto [upper_lo, upper_hi] = boneLengthRange(Joint::LElbow);
  const auto [fore_lo, fore_hi] = boneLengthRange(Joint::LWrist);
  const double upper = std::clamp(kUpperArmShare * arm, upper_lo * height, upper_hi * height);
  const double fore = std::clamp(arm - upper, fore_lo * height, fore_hi * height);
  for (int c = 0; c < 2; ++c) {
    const LimbChain& a = kLimbChains[c];
    const Eigen::Vector3d to_elbow = (pose[a.b] - pose[a.a]).normalized(),
                          to_wrist = (pose[a.c] - pose[a.b]).normalized();
    pose.set(a.b, pose[a.a] + upper * to_elbow);
    pose.set(a.c, pose[a.b] + fore * to_wrist);
  }
  return true;
}

// The articulated fit's options for the body fit.
ArticulatedFitOptions articulatedOptions(const BodyFitOptions& options) {
  ArticulatedFitOptions o;
  o.iterations = options.iterations;
  o.max_voxels = 3000;
  o.volume = options.volume;
  o.floor = true;  // the floor holds the legs up (articulated_fit.h)
  o.voxel_reach = options.voxel_reach;
  return o;
}

}  // namespace

bool fitBodyToVoxels(const LabelledCloud& cloud, const VoxelGrid& grid, Skeleton& pose,
                     BodyModel& model, const BodyFitOptions& options,
                     const std::vector<Ray>& rays) {
  // On the subject's own component: the visual hull's phantom islands would pull limbs to them.
  const FitVoxels voxels = fitVoxels(largestComponent(cloud, grid));
  if (voxels.boundary.size() < 50 || !pose.complete()) return false;
  const DistanceField field(voxels.all, grid);
  const ArticulatedFitOptions o = articulatedOptions(options);
  Skeleton start = pose;
  if (options.square_torso) squareTorso(start, options.across);
  Skeleton fitted = start;
  const ArticulatedFit fit = fitArticulated(voxels.boundary, field, model, fitted, o, rays);
  if (!fit.applied) return false;
  // The torso's length (kNeckDrops), where the frame's own lengths are measured.
  if (options.height > 0) {
    const BodyModel start_model = model;
    double best = kNeckDropGain * fit.cost_after;
    for (double drop : kNeckDrops) {
      Skeleton lowered = withNeckLowered(start, drop * options.height);
      BodyModel lowered_model = start_model;
      lowered_model.updateLengths(lowered);
      const ArticulatedFit f =
          fitArticulated(voxels.boundary, field, lowered_model, lowered, o, rays);
      if (f.applied && f.cost_after < best)
        best = f.cost_after, fitted = lowered, model = lowered_model;
      if (drop == kNeckDrops[0] && !(f.applied && f.cost_after < kNeckProbeGain * fit.cost_after))
        break;
    }
  }
  // The arms' lengths from the hands' tips, then fitted again at those lengths.
  if (options.height > 0 && armsFromHandTips(field, options.height, fitted)) {
    model.updateLengths(fitted);
    fitArticulated(voxels.boundary, field, model, fitted, o, rays);
  }
  pose = fitted;
  model.updateLengths(pose);  // the torso squared: the shoulder and hip widths may have changed
  return true;
}

double legsSwappedCostRatio(const LabelledCloud& cloud, const VoxelGrid& grid, const Skeleton& pose,
                            const BodyModel& model, const BodyFitOptions& options,
                            const std::vector<Ray>& rays) {
  const FitVoxels voxels = fitVoxels(largestComponent(cloud, grid));
  if (voxels.boundary.size() < 50 || !pose.complete()) return 1.0;
  const DistanceField field(voxels.all, grid);
  const ArticulatedFitOptions o = articulatedOptions(options);
  Skeleton own = pose, swapped = pose;
  for (const auto& [l, r] :
       {std::make_pair(Joint::LKnee, Joint::RKnee), std::make_pair(Joint::LAnkle, Joint::RAnkle)}) {
    swapped.set(l, pose[r]);
    swapped.set(r, pose[l]);
  }
  BodyModel swapped_model = model;
  swapped_model.updateLengths(swapped);
  const ArticulatedFit a = fitArticulated(voxels.boundary, field, model, own, o, rays);
  const ArticulatedFit b = fitArticulated(voxels.boundary, field, swapped_model, swapped, o, rays);
  if (!a.applied || !b.applied || a.cost_after <= 0) return 1.0;
  return b.cost_after / a.cost_after;
}

}  // namespace voxcap

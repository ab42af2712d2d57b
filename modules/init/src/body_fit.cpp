#include "voxcap/init/body_fit.h"

#include <algorithm>
#include <cmath>

#include "voxcap/carving/components.h"
#include "voxcap/fitting/articulated_fit.h"
#include "voxcap/fitting/distance_field.h"
#include "voxcap/init/pose3d.h"

namespace voxcap {
namespace {

// The arms measured from the hands (armsFromHandTips). handReach's walk, started at the true
// wrists of the carved synthetic bodies (arms away from the body), stops 0.109 H past them on the
// procedural body and 0.098 and 0.116 H on MakeHuman's two arms; the upper arm's share of the arm
// is 0.56 in Drillis & Contini's proportions, 0.54 in CMU 07's skeleton and 0.51 in MakeHuman's.
constexpr double kHandPastWrist = 0.108;  // fraction of the height
constexpr double kUpperArmShare = 0.535;
constexpr double kMinHandReach = 0.03, kMaxHandReach = 0.15;  // fractions of the height

// The torso's length and the neck's, by the fit (ours). The start's neck lies a head-to-neck
// length (boneLengthRange: at most 0.105 H) below the head, and its torso reaches from there to the
// pelvis. A subject with a short torso and a long neck is started far off: CMU 12_03's skeleton has
// a torso of 0.20 H and its head centre 0.17 H above the neck (the built-in body: 0.29 and 0.10),
// and its start's neck stood 12 cm high, the pelvis 5 cm low. So the fit also runs from the start
// with the neck lowered down the torso's axis by each of kNeckDrops (fractions of the height; the
// head, shoulders and pelvis stay), and the best of those is taken when it explains the voxels
// clearly better, its cost under kNeckDropGain times the start's. A lower neck often costs a little
// less whatever the truth: by 1-8% on MakeHuman, whose start's neck is already 4-6 cm low, and by
// up to 4% on the built-in body; on 12_03 by 12-20% (init alone: 55.3 -> 45.7 mm, the neck 117 ->
// 34 mm; no other bench_init case changed). The middle drop is tried first, and the others only
// where it cost under kNeckProbeGain times the start's (on 12_03 at most 0.88 of it; the same
// choices as trying all four on every bench_init case): each fit is a fifth of the whole
// initialisation's time, and the four on every frame took init alone on the built-in combo from 39
// to 21 fps (one: 33 -> 23 fps, one core). The MakeHuman combo comes nearest the margin: a lowered
// neck at 0.923 of its start's cost.
constexpr double kNeckDrops[] = {0.06, 0.03, 0.09, 0.12};
constexpr double kNeckDropGain = 0.9, kNeckProbeGain = 0.95;

// Legs that fit the voxels better with their sides swapped (legsSwappedProblem). Rendered whole at
// 20-30 fps, the shared clips gave three such frames that init alone accepted: CMU 131_01 frames 106
// and 115 (the legs swapped front to back in a stride with the feet nearly in line across the body:
// 164 and 172 mm; the swapped legs cost 0.78 and 0.89 of them) and 12_03 frame 107 (mirrored whole,
// 219 mm; 0.77). On the frames bench_init.sh accepts they cost 0.98 of the pose's at least (the
// MakeHuman combo's frame 49, at 50 mm), 1.02 on the procedural gestures (legs apart and still).
constexpr double kMinLegsSwappedCost = 0.95;

// `pose` with its neck moved `drop` metres down the torso's axis, nothing else.
Skeleton withNeckLowered(const Skeleton& pose, double drop) {
  Skeleton out = pose;
  out.set(Joint::Neck, pose[Joint::Neck] - drop * (pose[Joint::Neck] - pose[Joint::Pelvis]).normalized());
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
  for (const auto& [l, r, centre] : {std::make_tuple(Joint::LShoulder, Joint::RShoulder, Joint::Neck),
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

// How far the voxels reach past a fitted wrist along its forearm (metres): the hand's tip. None when
// they end at the wrist (no hand seen) or go on past kMaxHandReach (a hand on the thigh or the torso).
std::optional<double> handReach(const DistanceField& field, const Skeleton& pose, Joint elbow, Joint wrist, double height) {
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

// The arms' lengths measured from the hands' tips (ours): shoulder to tip along the fitted arm, less
// a hand (kHandPastWrist), is the arm, shared between upper arm and forearm in kUpperArmShare and
// kept within the anthropometric ranges; both arms alike. False (nothing changed) when neither hand's
// tip is seen.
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
    const Eigen::Vector3d to_elbow = (pose[a.b] - pose[a.a]).normalized(), to_wrist = (pose[a.c] - pose[a.b]).normalized();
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
  o.floor = true;  // init alone, with the short reach: MakeHuman gestures 62.8 -> 61.3 mm, combo 51.7 -> 50.4
  o.voxel_reach = options.voxel_reach;
  return o;
}

}  // namespace

Skeleton withBoneLengths(const Skeleton& pose, const Skeleton& lengths) {
  Skeleton out = pose;
  const Joint order[] = {Joint::Neck,   Joint::Head,   Joint::LShoulder, Joint::RShoulder, Joint::LElbow,
                         Joint::RElbow, Joint::LWrist, Joint::RWrist,    Joint::LHip,      Joint::RHip,
                         Joint::LKnee,  Joint::RKnee,  Joint::LAnkle,    Joint::RAnkle};
  for (Joint j : order) {
    const Joint parent = jointParent(j);
    const Eigen::Vector3d d = pose[j] - pose[parent];
    if (d.norm() > 1e-9) out.set(j, out[parent] + d.normalized() * lengths.boneLength(j));
  }
  return out;
}

bool fitBodyToVoxels(const LabelledCloud& cloud, double voxel_size, Skeleton& pose, BodyModel& model,
                     const BodyFitOptions& options, const std::vector<Ray>& rays) {
  // On the subject's own component: the visual hull's phantom islands would pull limbs to them.
  const FitVoxels voxels = fitVoxels(largestComponent(cloud, voxel_size));
  if (voxels.boundary.size() < 50 || !pose.complete()) return false;
  const DistanceField field(voxels.all, voxel_size);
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
      const ArticulatedFit f = fitArticulated(voxels.boundary, field, lowered_model, lowered, o, rays);
      if (f.applied && f.cost_after < best) best = f.cost_after, fitted = lowered, model = lowered_model;
      if (drop == kNeckDrops[0] && !(f.applied && f.cost_after < kNeckProbeGain * fit.cost_after)) break;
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

double legsSwappedCostRatio(const LabelledCloud& cloud, double voxel_size, const Skeleton& pose, const BodyModel& model,
                             const BodyFitOptions& options, const std::vector<Ray>& rays) {
  const FitVoxels voxels = fitVoxels(largestComponent(cloud, voxel_size));
  if (voxels.boundary.size() < 50 || !pose.complete()) return 1.0;
  const DistanceField field(voxels.all, voxel_size);
  const ArticulatedFitOptions o = articulatedOptions(options);
  Skeleton own = pose, swapped = pose;
  for (const auto& [l, r] : {std::make_pair(Joint::LKnee, Joint::RKnee), std::make_pair(Joint::LAnkle, Joint::RAnkle)}) {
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

std::string legsSwappedProblem(const LabelledCloud& cloud, double voxel_size, const Skeleton& pose, const BodyModel& model,
                               const BodyFitOptions& options, const std::vector<Ray>& rays) {
  const double ratio = legsSwappedCostRatio(cloud, voxel_size, pose, model, options, rays);
  if (ratio >= kMinLegsSwappedCost) return {};
  return "its legs fit the voxels " + std::to_string(static_cast<int>(std::lround(100 * (1 - ratio)))) +
         "% better the other way round: which leg is left is not known";
}

std::string fittedBodyProblem(const LabelledCloud& cloud, double voxel_size, const Skeleton& pose, const BodyModel& model,
                              double height, const BodyFitOptions& options, const std::vector<Ray>& rays) {
  if (std::string problem = fittedPoseProblem(pose, height); !problem.empty()) return problem;
  return legsSwappedProblem(cloud, voxel_size, pose, model, options, rays);
}

}  // namespace voxcap

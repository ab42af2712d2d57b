#include "voxcap/init/detection_init.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "voxcap/core/limb_reach.h"
#include "voxcap/core/parallel.h"
#include "voxcap/detection/extremities.h"
#include "voxcap/fitting/articulated_fit.h"
#include "voxcap/fitting/distance_field.h"
#include "voxcap/init/init_checks.h"
#include "voxcap/motion/procedural_motion.h"

namespace voxcap {
namespace {

// The detection's head-to-foot length along the body over the standing height (the procedural
// and MakeHuman bodies of the synthetic captures: 1.07-1.10).
constexpr double kLengthPerHeight = 1.09;
// A plausible subject's height, metres.
constexpr double kMinHeight = 1.0, kMaxHeight = 2.4;
// The two feet's unit toe directions (ankle to tip, level) agree when their sum is at least this
// long: within 120 degrees of each other.
constexpr double kMinToesAgreement = 1.0;
// A fitted hypothesis whose more forward knee lies this far (a fraction of the height) behind its
// hip-ankle line bends its knees backwards: it faces the wrong way. Half the KneesForward check's
// (init_checks.h): here a body turned round is told from the right one, not a pose from none.
constexpr double kMaxKneesBack = 0.025;
// The hypotheses' screening: the fit's first step's cost, on this many voxels; the refined fits'
// voxels, as the standing template's (template_init.cpp).
constexpr int kScreenVoxels = 1500, kRefineVoxels = 3000;

struct Hypothesis {
  Skeleton pose;
  double cost = 0.0;
};

}  // namespace

DetectionInit initFromDetection(const LabelledCloud& cloud, const VoxelGrid& grid,
                                const DetectionInitOptions& options, const std::vector<Ray>& rays) {
  DetectionInit out;
  ExtremityOptions detect;
  detect.volume = options.volume;
  out.detection = detectExtremities(cloud, grid, detect);
  const BodyDetection& d = out.detection;
  if (!d.ok) {
    out.reason = "no whole body detected: " + d.reason;
    return out;
  }
  out.height = options.height > 0 ? options.height : d.length / kLengthPerHeight;
  if (out.height < kMinHeight || out.height > kMaxHeight) {
    out.reason = "implausible subject height " + std::to_string(out.height) + " m";
    return out;
  }
  std::vector<Eigen::Vector3d> hands, feet;
  // The feet point from the ankle to the toes (a foot's tip, farther along the body than its heel):
  // the way the subject faces, within a right angle, which the fit cost alone does not tell.
  Eigen::Vector3d toes = Eigen::Vector3d::Zero();
  for (const Extremity& e : d.extremities)
    if (e.kind == ExtremityKind::Hand) {
      hands.push_back(e.joint);
    } else if (e.kind == ExtremityKind::Foot) {
      feet.push_back(e.joint);
      Eigen::Vector3d toe = e.tip - e.joint;
      toe.z() = 0;
      if (toe.norm() > 0) toes += toe.normalized();
    }

  // The detected feet's tips where the two agree (a tip can be the heel: a hint, not a rule).
  const bool toes_agree = toes.norm() >= kMinToesAgreement;

  const FitVoxels voxels = fitVoxels(cloud);
  const DistanceField field(voxels.all, grid);
  // `pose` fitted in place, floor held (a start's legs cannot sink through it): its cost.
  auto fit = [&](Skeleton& pose, const BodyModel& model, int iterations, int max_voxels) {
    ArticulatedFitOptions o;
    o.iterations = iterations;
    o.max_voxels = max_voxels;
    o.volume = options.volume;
    o.floor = true;
    const ArticulatedFit f = fitArticulated(voxels.boundary, field, model, pose, o, rays);
    return f.cost_after;
  };
  const BodyDimensions dims = BodyDimensions::fromHeight(out.height);
  const Eigen::Vector3d up = d.up;

  // Every heading, hand and foot assignment: the template leaning along the torso's axis, its
  // pelvis at the core, each limb reaching for its detected joint (elbows bending back and down,
  // knees forwards). Each is screened by its cost after one step. A third hand assignment keeps
  // the template's hanging arms: arms held against the body leave no hand to find, and what is
  // found then is another bump of the trunk (a shoulder, an elbow).
  const int hand_assignments = hands.empty() ? 1 : 3;
  std::vector<Hypothesis> screened;
  for (int h = 0; h < options.headings; ++h)
    for (int hand = 0; hand < hand_assignments; ++hand)
      for (int foot = 0; foot < 2; ++foot) {
        KinematicPose kp;
        kp.heading = 2 * M_PI * h / options.headings;
        const Eigen::Vector3d forward(std::cos(kp.heading), std::sin(kp.heading), 0.0);
        const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(forward);
        kp.lean = std::atan2(up.dot(forward), up.z());
        kp.side_lean = std::atan2(up.dot(left), up.z());
        kp.pelvis = d.core;
        Skeleton pose = forwardKinematics(dims, kp);
        const Eigen::Vector3d elbow_bend = -forward - up, knee_bend = forward;
        // A hand the detection did not find keeps the template's arm.
        for (std::size_t k = 0; k < hands.size() && hand < 2; ++k)
          reachFor(pose, kLimbChains[(k + hand) % 2], hands[k], elbow_bend);
        reachFor(pose, kLimbChains[2], feet[foot], knee_bend);
        reachFor(pose, kLimbChains[3], feet[1 - foot], knee_bend);
        screened.push_back({pose, 0.0});
      }
  parallelFor(static_cast<int>(screened.size()), [&](int k) {
    Hypothesis& hyp = screened[k];
    hyp.cost = fit(hyp.pose, BodyModel::fromSkeleton(hyp.pose), 1, kScreenVoxels);
  });
  std::sort(screened.begin(), screened.end(),
            [](const Hypothesis& a, const Hypothesis& b) { return a.cost < b.cost; });
  out.hypotheses = static_cast<int>(screened.size());

  // The best few fitted to the end. A front-to-back turned body fits the voxels about as well, so
  // the kept pose is, in this order: one whose knees do not bend backwards (KneesForward,
  // init_checks.h), one facing the way the toes point, the lowest cost.
  const double max_knees_back = kMaxKneesBack * out.height;
  auto rank = [&](const Skeleton& pose, double cost) {
    const bool knees_back = kneesAhead(pose) < -max_knees_back;
    const bool against_toes = toes_agree && torsoForward(pose).dot(toes) < 0;
    return std::make_tuple(knees_back, against_toes, cost);
  };
  const int refined = std::min<int>(options.refined, static_cast<int>(screened.size()));
  std::vector<Hypothesis> fitted(screened.begin(), screened.begin() + refined);
  std::vector<BodyModel> models(refined);
  parallelFor(refined, [&](int k) {
    Hypothesis& hyp = fitted[k];
    models[k] = BodyModel::fromSkeleton(hyp.pose);
    hyp.cost = fit(hyp.pose, models[k], options.iterations, kRefineVoxels);
  });
  bool any = false;
  std::tuple<bool, bool, double> best;
  for (int k = 0; k < refined; ++k) {
    const auto r = rank(fitted[k].pose, fitted[k].cost);
    if (!any || r < best) {
      any = true;
      best = r;
      out.cost = fitted[k].cost;
      out.pose = fitted[k].pose;
      out.model = models[k];
    }
  }
  if (!any) {
    out.reason = "no hypothesis fitted the voxels";
    return out;
  }
  out.ok = true;
  return out;
}

}  // namespace voxcap

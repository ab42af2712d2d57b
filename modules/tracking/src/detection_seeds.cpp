#include "voxcap/tracking/detection_seeds.h"

#include "voxcap/core/body_model.h"
#include "voxcap/core/limb_reach.h"

namespace voxcap {
namespace {

// The targets of a pair of chains (left first), in the assignment nearer the pose's own chain
// ends; one target goes to the nearer side's chain, the other keeps its end.
struct PairTargets {
  const Eigen::Vector3d* target[2] = {nullptr, nullptr};
};

PairTargets nearestAssignment(const std::vector<Eigen::Vector3d>& found, const Skeleton& pose,
                              const LimbChain& left, const LimbChain& right) {
  PairTargets out;
  const Eigen::Vector3d& l = pose[left.c];
  const Eigen::Vector3d& r = pose[right.c];
  if (found.size() == 1) {
    out.target[(found[0] - l).norm() <= (found[0] - r).norm() ? 0 : 1] = &found[0];
  } else if (found.size() >= 2) {
    const double straight = (found[0] - l).norm() + (found[1] - r).norm();
    const double crossed = (found[1] - l).norm() + (found[0] - r).norm();
    const bool swap = crossed < straight;
    out.target[0] = &found[swap ? 1 : 0];
    out.target[1] = &found[swap ? 0 : 1];
  }
  return out;
}

void reachPair(Skeleton& pose, const PairTargets& t, int left, unsigned held) {
  for (int k = 0; k < 2; ++k) {
    if (!t.target[k] || (held >> (left + k) & 1u)) continue;
    const LimbChain& ch = kLimbChains[left + k];
    reachFor(pose, ch, *t.target[k], pose[ch.b] - pose[ch.a]);
  }
}

PairTargets swapped(const PairTargets& t) {
  PairTargets out;
  out.target[0] = t.target[1];
  out.target[1] = t.target[0];
  return out;
}

}  // namespace

std::vector<Skeleton> detectionSeeds(const BodyDetection& detection, const Skeleton& pose,
                                     unsigned held) {
  std::vector<Eigen::Vector3d> hands, feet;
  for (const Extremity& e : detection.extremities) {
    if (e.kind == ExtremityKind::Hand) hands.push_back(e.joint);
    if (e.kind == ExtremityKind::Foot) feet.push_back(e.joint);
  }
  if (!detection.ok || feet.empty() || !pose.complete()) return {};
  const LimbChain &la = kLimbChains[0], &ra = kLimbChains[1], &ll = kLimbChains[2],
                  &rl = kLimbChains[3];
  const PairTargets arms = nearestAssignment(hands, pose, la, ra);
  const PairTargets legs = nearestAssignment(feet, pose, ll, rl);
  std::vector<Skeleton> seeds;
  auto seed = [&](const PairTargets& a, const PairTargets& l) {
    Skeleton s = pose;
    reachPair(s, a, 0, held);
    reachPair(s, l, 2, held);
    seeds.push_back(s);
  };
  seed(arms, legs);
  if (!hands.empty()) seed(swapped(arms), legs);
  seed(arms, swapped(legs));
  return seeds;
}

Skeleton hangingArms(const Skeleton& pose, unsigned held) {
  Skeleton s = pose;
  const Eigen::Vector3d down = (pose[Joint::Pelvis] - pose[Joint::Neck]).normalized();
  for (int k = 0; k < 2; ++k) {
    if (held >> k & 1u) continue;
    const LimbChain& ch = kLimbChains[k];
    const double upper = pose.boneLength(ch.b), fore = pose.boneLength(ch.c);
    s.set(ch.b, s[ch.a] + upper * down);
    s.set(ch.c, s[ch.b] + fore * down);
  }
  return s;
}

}  // namespace voxcap

#include "voxcap/init/sides.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "part_voxels.h"
#include "voxcap/carving/components.h"
#include "voxcap/core/principal_axis.h"

namespace voxcap {
namespace {

using init_detail::centroid;
using init_detail::PartVoxels;

// The feet's toe directions (facingFromFeet) contradict each other when their sum of unit vectors
// is shorter than this fraction of their number, and feetPointing's weighted axes likewise.
constexpr double kMinToeAgreement = 0.15;
// Toe vectors (shin to toe, seen from above) whose lengths sum to under this many metres point
// nowhere: the fallback facing is taken.
constexpr double kMinToeReach = 0.02;
// The chest band: from kChestBandLo to kChestBandHi of the way from pelvis to neck, within
// kChestReach metres of the torso's axis.
constexpr double kChestBandLo = 0.45, kChestBandHi = 0.70, kChestReach = 0.3;

// Both foot readers' bands, fractions of the height above the lowest voxel: the foot below the
// first, the shin just above it between the other two.
constexpr double kFootTop = 0.035, kShinBottom = 0.06, kShinTop = 0.09;

Eigen::Vector3d horizontal(Eigen::Vector3d v) {
  v.z() = 0;
  return v;
}

// feetPointing's foot: an island at least this many voxels, this many times as long as wide (the
// standing feet of both synthetic bodies: 2.1-2.5), with a shin within this many metres above.
constexpr int kMinFootVoxels = 8;
constexpr double kMinFootElongation = 1.3;
constexpr double kShinOverFoot = 0.12;

// bodyFitAcross takes the chest's axis only within 45 degrees of the junctions' shoulder and hip
// line.
const double kMaxChestTurnCos = std::cos(M_PI / 4);

}  // namespace

BodyPart mirrorPart(BodyPart p, LimbSides which) {
  const int i = idx(p);
  const bool arm = i >= idx(BodyPart::LUpperArm) && i <= idx(BodyPart::RLowerArm);
  const bool thigh = p == BodyPart::LUpperLeg || p == BodyPart::RUpperLeg;
  const bool shin = p == BodyPart::LLowerLeg || p == BodyPart::RLowerLeg;
  // L/R pairs are adjacent ids, the left one odd: 3/4, 5/6, 7/8, 9/10.
  if ((arm && which.arms) || (thigh && which.thighs) || (shin && which.shins))
    return static_cast<BodyPart>(i % 2 ? i + 1 : i - 1);
  return p;
}

std::optional<Eigen::Vector3d> facingFromFeet(const LabelledCloud& cloud, double height,
                                              const Eigen::Vector3d& fallback) {
  Eigen::Vector3d forward = Eigen::Vector3d::Zero();  // the feet's unit toe directions, summed
  double toes_length = 0;
  int feet = 0;
  for (BodyPart leg : {BodyPart::LLowerLeg, BodyPart::RLowerLeg}) {
    std::vector<Eigen::Vector3d> pts;
    double lo = 1e9;
    for (const VoxelPoint& v : cloud)
      if (v.label == static_cast<std::uint32_t>(idx(leg)))
        pts.emplace_back(v.x, v.y, v.z), lo = std::min(lo, static_cast<double>(v.z));
    if (pts.size() < 10) continue;
    std::vector<Eigen::Vector3d> foot, shin;
    for (const auto& p : pts) {
      if (p.z() < lo + kFootTop * height)
        foot.push_back(p);
      else if (p.z() > lo + kShinBottom * height && p.z() < lo + kShinTop * height)
        shin.push_back(p);
    }
    if (foot.size() < 4 || shin.size() < 4) continue;
    // Towards the toe: the foot voxel farthest from the shin, seen from above. The foot's centroid
    // lies only a few centimetres ahead of the ankle, less than a leaning shin moves it.
    const Eigen::Vector3d above = horizontal(centroid(shin));
    Eigen::Vector3d toe = above;
    for (const auto& p : foot)
      if ((horizontal(p) - above).squaredNorm() > (toe - above).squaredNorm()) toe = horizontal(p);
    const double reach = (toe - above).norm();
    if (reach == 0) continue;
    // That one voxel tells the toe's side, but its direction moves by a voxel's width over the
    // foot's length: an elongated foot's principal axis, over all its voxels, gives the direction.
    Eigen::Vector3d toward = (toe - above) / reach;
    std::vector<Eigen::Vector2d> sole;
    for (const auto& p : foot) sole.push_back(p.head<2>());
    const PrincipalAxis2d a = principalAxis(sole);
    if (a.along >= kMinFootElongation * kMinFootElongation * a.across) {
      const Eigen::Vector3d axis(a.axis.x(), a.axis.y(), 0.0);
      toward = axis.dot(toward) >= 0 ? axis : Eigen::Vector3d(-axis);
    }
    forward += toward;  // each foot weighs the same, however far its shin leans
    toes_length += reach;
    ++feet;
  }
  if (feet == 0 || toes_length < kMinToeReach) return horizontal(fallback).normalized();
  if (forward.norm() < kMinToeAgreement * feet) return std::nullopt;  // opposite ways
  return forward.normalized();
}

std::optional<Eigen::Vector3d> feetPointing(const LabelledCloud& cloud, const VoxelGrid& grid,
                                            double height) {
  if (cloud.empty()) return std::nullopt;
  double lo = 1e9;
  for (const VoxelPoint& v : cloud) lo = std::min(lo, static_cast<double>(v.z));
  LabelledCloud soles;
  std::vector<Eigen::Vector2d> shins;
  for (const VoxelPoint& v : cloud) {
    if (v.z < lo + kFootTop * height)
      soles.push_back(v);
    else if (v.z > lo + kShinBottom * height && v.z < lo + kShinTop * height)
      shins.emplace_back(v.x, v.y);
  }
  std::vector<int> sizes;
  const std::vector<int> island = componentIds(soles, grid, &sizes);
  std::vector<int> largest(sizes.size());
  std::iota(largest.begin(), largest.end(), 0);
  std::sort(largest.begin(), largest.end(), [&](int a, int b) { return sizes[a] > sizes[b]; });
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double weights = 0;
  for (std::size_t k = 0;
       k < std::min<std::size_t>(2, largest.size()) && sizes[largest[k]] >= kMinFootVoxels; ++k) {
    std::vector<Eigen::Vector2d> pts;
    for (std::size_t i = 0; i < soles.size(); ++i)
      if (island[i] == largest[k]) pts.emplace_back(soles[i].x, soles[i].y);
    const PrincipalAxis2d a = principalAxis(pts);
    if (a.along < kMinFootElongation * kMinFootElongation * a.across)
      continue;  // a heel, toes or a phantom: no axis
    Eigen::Vector2d shin = Eigen::Vector2d::Zero();
    int n = 0;
    for (const auto& p : shins)
      if ((p - a.mean).norm() < kShinOverFoot) shin += p, ++n;
    if (n < 4) continue;
    // The shin stands over the heel: the toes lie the other way. Each foot weighs as its island is
    // long for its width (spread along over across): a heel raised leaves the toes, an island
    // nearly as wide as long whose axis can run across the foot.
    const double weight = a.along / a.across;
    sum += weight * ((a.mean - shin / n).dot(a.axis) >= 0 ? a.axis : Eigen::Vector2d(-a.axis));
    weights += weight;
  }
  if (weights == 0 || sum.norm() < kMinToeAgreement * weights) return std::nullopt;
  return Eigen::Vector3d(sum.x(), sum.y(), 0.0).normalized();
}

SideVotes sideVotes(const LabelledCloud& cloud, const Eigen::Vector3d& facing) {
  const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(facing);
  const PartVoxels parts(cloud);
  const Eigen::Vector3d torso = centroid(parts.of(BodyPart::Torso));
  // How far the labelled-left segments lie to the subject's left of the labelled-right ones.
  auto vote = [&](std::initializer_list<BodyPart> lefts) {
    double v = 0;
    for (BodyPart p : lefts) {
      const BodyPart r = mirrorPart(p, {true, true, true});
      if (!parts.of(p).empty()) v += (centroid(parts.of(p)) - torso).dot(left);
      if (!parts.of(r).empty()) v -= (centroid(parts.of(r)) - torso).dot(left);
    }
    return v;
  };
  SideVotes votes;
  votes.arms = vote({BodyPart::LUpperArm, BodyPart::LLowerArm});
  votes.legs = vote({BodyPart::LUpperLeg, BodyPart::LLowerLeg});
  votes.shins = vote({BodyPart::LLowerLeg});
  return votes;
}

LimbSides resolveSides(LabelledCloud& cloud, const Eigen::Vector3d& facing, SideVotes* after) {
  // The shins on their own: seen at an angle, a walker's legs cross in depth, and the view's image
  // side that holds one thigh holds the other leg's shin. The arms, judged the same way, gained
  // nothing (docs/method.md).
  const SideVotes votes = sideVotes(cloud, facing);
  LimbSides swap;
  swap.arms = votes.arms < 0;
  swap.thighs = votes.legs < 0;
  swap.shins = votes.shins < 0;
  if (swap.arms || swap.thighs || swap.shins)
    for (VoxelPoint& v : cloud)
      v.label = static_cast<std::uint32_t>(idx(mirrorPart(static_cast<BodyPart>(v.label), swap)));
  if (after) {
    // A swapped pair's vote changes sign (the torso's centroid stays); the legs' vote is the
    // thighs' share (legs - shins) plus the shins'.
    const double thighs = votes.legs - votes.shins;
    after->arms = std::abs(votes.arms);
    after->shins = std::abs(votes.shins);
    after->legs = (swap.thighs ? -thighs : thighs) + after->shins;
  }
  return swap;
}

std::optional<Eigen::Vector3d> chestAcross(const LabelledCloud& cloud, const Skeleton& pose) {
  // The voxels 45% to 70% of the way up from pelvis to neck (below the shoulders, above the hips,
  // where a reaching arm would turn the axis), within 30 cm of the torso's axis, whatever their
  // labels: the one view's Step 2 gives the chest's sides to the arms' regions, so the torso's
  // label alone runs along that view's line of sight. Arms by the body only add to the width.
  const Eigen::Vector3d mid = 0.5 * (pose[Joint::Neck] + pose[Joint::Pelvis]);
  const double z0 = pose[Joint::Pelvis].z(), dz = pose[Joint::Neck].z() - z0;
  std::vector<Eigen::Vector2d> chest;
  for (const VoxelPoint& v : cloud) {
    const Eigen::Vector2d p(v.x, v.y);
    if (v.z >= z0 + kChestBandLo * dz && v.z <= z0 + kChestBandHi * dz &&
        (p - mid.head<2>()).norm() <= kChestReach)
      chest.push_back(p);
  }
  if (chest.size() < 20) return std::nullopt;
  const Eigen::Vector2d a = principalAxis(chest).axis;
  return Eigen::Vector3d(a.x(), a.y(), 0.0);
}

std::optional<Eigen::Vector3d> bodyFitAcross(const LabelledCloud& cloud, const VoxelGrid& grid,
                                             double height, const Skeleton& pose) {
  // The feet's axis overrules the junctions' shoulder and hip line however far it lies from it: the
  // junctions can be 30-70 degrees round. A round chest band (arms raised) gives an axis at random,
  // so the chest's is taken only near the junctions' line (docs/method.md, "The body fit's
  // left-right axis").
  if (const auto feet = feetPointing(cloud, grid, height))
    return Eigen::Vector3d::UnitZ().cross(*feet);
  Eigen::Vector3d junctions = torsoLeft(pose);
  junctions.z() = 0;
  const auto chest = chestAcross(cloud, pose);
  if (chest && std::abs(chest->dot(junctions.normalized())) >= kMaxChestTurnCos) return chest;
  return std::nullopt;
}

}  // namespace voxcap

#include "voxcap/init/pose3d.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "part_voxels.h"
#include "voxcap/core/voxel_index.h"
#include "voxcap/init/region_model.h"

namespace voxcap {
namespace {

using init_detail::centroid;
using init_detail::PartVoxels;

// The torso/upper-arm junction runs down the side of the torso from the top of the shoulder to the
// armpit (further still when the arm hangs by the body); the shoulder joint is near its top, so the
// joint is the centroid of the junction's highest part (docs/method.md, Sec. 3.3).
constexpr double kShoulderJunctionTop = 1.0 / 3.0;

// How far the shoulder joints may sit below (and above) the neck joint, along the torso's axis, in
// fractions of the height: the skeletons we know range from 0.024 H above to 0.056 H below. With
// the arms by the body the junction runs down to the hip and even its highest part lies low.
constexpr double kMaxShoulderDrop = 0.06, kMaxShoulderRise = 0.03;

// Thigh over thigh plus shin: 0.245 H and 0.246 H in Drillis & Contini's proportions. Measured as
// the junction between the labelled thigh and shin voxels, the split came out 0.55 on both
// synthetic bodies (truth 0.50): the knees 3-6 cm low.
constexpr double kThighShareOfLeg = 0.245 / 0.491;

// A head centre this far (a fraction of the height) below the top of the voxels is not at the top.
constexpr double kMaxHeadBelowTop = 0.2;

// Placing the ends and measuring the model, fractions of the height H unless said otherwise.
constexpr double kForearmPrior = 0.146;    // elbow to wrist, before the rigid constraints settle it
constexpr double kFootLayer = 0.03;        // the foot: shin/foot voxels this far above their lowest
constexpr double kAnkleAboveFoot = 0.045;  // an ankle's height above the foot's centroid
constexpr double kSkullPastNeck =
    0.07;  // head voxels this far past the neck, along the head, are the skull
constexpr double kMinLengthOfRange = 0.5,
                 kMaxLengthOfRange = 1.6;  // a raw bone outside these
                                           // multiples of its range is refused
constexpr double kRadiusSpanLo = 0.15,
                 kRadiusSpanHi = 0.85;  // the part of a segment whose voxels give its radius
constexpr double kMinRadiusOfPrior = 0.7,
                 kMaxRadiusOfPrior = 1.3;  // a measured radius stays within these of the prior

}  // namespace

std::pair<double, double> boneLengthRange(Joint j) {
  // About +-10% around the Drillis & Contini proportions (shoulder and hip: half the joint spacing;
  // neck: the torso, neck to root; head: neck to head centre); the upper arm reaches lower, to
  // 0.14 H, as some skeletons' shoulder joints sit further out. Wider ranges let the junctions'
  // lengths through (docs/method.md, Sec. 3.3).
  switch (j) {
    case Joint::LElbow:
    case Joint::RElbow:
      return {0.140, 0.205};
    case Joint::LWrist:
    case Joint::RWrist:
      return {0.131, 0.161};
    case Joint::LKnee:
    case Joint::RKnee:
      return {0.220, 0.270};
    case Joint::LAnkle:
    case Joint::RAnkle:
      return {0.221, 0.271};
    case Joint::Neck:
      return {0.256, 0.314};
    case Joint::Head:
      return {0.085, 0.105};
    case Joint::LShoulder:
    case Joint::RShoulder:
      return {0.094, 0.116};
    case Joint::LHip:
    case Joint::RHip:
      return {0.045, 0.058};
    default:
      return {0.0, 0.0};
  }
}

Pose3d poseFromLabelledVoxels(const LabelledCloud& cloud, const VoxelGrid& grid, double H,
                              const InitCheckLimits& limits) {
  Pose3d out;
  const PartVoxels parts(cloud);
  for (int p = 1; p <= kNumParts; ++p)
    if (parts.points[p].size() < 8) {
      out.reason = std::string("too few voxels labelled ") + partName(static_cast<BodyPart>(p));
      return out;
    }
  // Junction voxels: 26-neighbours with another label; a joint is their centroid, or that of the
  // highest `top_fraction` of them (see kShoulderJunctionTop).
  // The voxels' own grid (voxel_cells.h): a neighbour is one array read.
  const VoxelIndex cells(cloud, grid);
  auto junction = [&](BodyPart a, BodyPart b, double top_fraction = 1.0) {
    std::vector<Eigen::Vector3d> found;
    for (BodyPart self : {a, b}) {
      const std::uint32_t other = static_cast<std::uint32_t>(idx(self == a ? b : a));
      for (const Eigen::Vector3d& p : parts.of(self)) {
        const std::size_t c = static_cast<std::size_t>(cells.slotAt(p));
        const auto& around = cells.neighbours();
        if (std::any_of(around.begin(), around.end(), [&](std::ptrdiff_t o) {
              const int j = cells.voxelAt(c + o);
              return j >= 0 && cloud[j].label == other;
            }))
          found.push_back(p);
      }
    }
    const int n = static_cast<int>(found.size());
    if (n == 0) return std::make_pair(Eigen::Vector3d(Eigen::Vector3d::Zero()), 0);
    const int keep = std::max(1, static_cast<int>(std::lround(top_fraction * n)));
    std::nth_element(
        found.begin(), found.begin() + (keep - 1), found.end(),
        [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) { return x.z() > y.z(); });
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i = 0; i < keep; ++i) sum += found[i];
    return std::make_pair(Eigen::Vector3d(sum / keep), n);
  };

  Skeleton& s = out.pose;
  auto need = [&](BodyPart a, BodyPart b, Joint j, double top_fraction = 1.0) {
    const auto [p, n] = junction(a, b, top_fraction);
    if (n == 0) {
      out.reason = std::string("no junction between ") + partName(a) + " and " + partName(b);
      return false;
    }
    s.set(j, p);
    return true;
  };
  if (!need(BodyPart::Head, BodyPart::Torso, Joint::Neck)) return out;
  const BodyPart ua[2] = {BodyPart::LUpperArm, BodyPart::RUpperArm},
                 la[2] = {BodyPart::LLowerArm, BodyPart::RLowerArm};
  const BodyPart ul[2] = {BodyPart::LUpperLeg, BodyPart::RUpperLeg},
                 ll[2] = {BodyPart::LLowerLeg, BodyPart::RLowerLeg};
  const Joint sh[2] = {Joint::LShoulder, Joint::RShoulder}, el[2] = {Joint::LElbow, Joint::RElbow},
              wr[2] = {Joint::LWrist, Joint::RWrist}, hp[2] = {Joint::LHip, Joint::RHip},
              kn[2] = {Joint::LKnee, Joint::RKnee}, an[2] = {Joint::LAnkle, Joint::RAnkle};
  for (int i = 0; i < 2; ++i) {
    if (!need(BodyPart::Torso, ua[i], sh[i], kShoulderJunctionTop) || !need(ua[i], la[i], el[i]) ||
        !need(BodyPart::Torso, ul[i], hp[i]) || !need(ul[i], ll[i], kn[i]))
      return out;
    // The torso region reaches kPelvisBelowHips below the hip joints (region_model.h).
    s.set(hp[i], s[hp[i]] + kPelvisBelowHips * H * Eigen::Vector3d::UnitZ());
    // Wrist: along the lower arm's axis (elbow to the centroid of its voxels, robust to stray
    // voxels), at the forearm's length; the rigid constraints below settle the length.
    const Eigen::Vector3d fore = (centroid(parts.of(la[i])) - s[el[i]]).normalized();
    s.set(wr[i], s[el[i]] + fore * kForearmPrior * H);
    // Ankle: an ankle's height above the centroid of the foot, not on the shin's axis through all
    // its voxels, which leans towards the phantom volume between the feet that a visual hull keeps:
    // phantoms float, the foot stands on the floor.
    double lo = 1e9;
    for (const auto& p : parts.of(ll[i])) lo = std::min(lo, p.z());
    std::vector<Eigen::Vector3d> foot;
    for (const auto& p : parts.of(ll[i]))
      if (p.z() < lo + kFootLayer * H) foot.push_back(p);
    s.set(an[i], centroid(foot) + kAnkleAboveFoot * H * Eigen::Vector3d::UnitZ());
  }
  s.set(Joint::Pelvis, 0.5 * (s[Joint::LHip] + s[Joint::RHip]));
  // Head centre: the head voxels beyond the neck part.
  const Eigen::Vector3d head_dir =
      (centroid(parts.of(BodyPart::Head)) - s[Joint::Neck]).normalized();
  std::vector<Eigen::Vector3d> skull;
  for (const auto& p : parts.of(BodyPart::Head))
    if ((p - s[Joint::Neck]).dot(head_dir) > kSkullPastNeck * H) skull.push_back(p);
  s.set(Joint::Head, skull.size() > 5 ? centroid(skull) : centroid(parts.of(BodyPart::Head)));

  // Rigid-body constraints, from the root outwards: every bone keeps the direction the junctions
  // give it, with its length made equal left and right and kept within the anthropometric range
  // (a fraction of the height, boneLengthRange); the rest of the chain moves with its joint.
  const Skeleton measured = s;
  auto place = [&](Joint from, Joint to, double length) {
    Eigen::Vector3d d = measured[to] - measured[from];
    if (d.norm() < 1e-9) d = -Eigen::Vector3d::UnitZ();
    s.set(to, s[from] + d.normalized() * length);
  };
  auto clampedLength = [&](Joint l, Joint r) {
    const auto [lo, hi] = boneLengthRange(l);
    const double raw =
        r == l ? measured.boneLength(l) : 0.5 * (measured.boneLength(l) + measured.boneLength(r));
    return std::make_pair(raw, std::clamp(raw, lo * H, hi * H));
  };
  // Head and neck, then the root below the neck.
  place(Joint::Head, Joint::Neck, clampedLength(Joint::Head, Joint::Head).second);
  {
    Eigen::Vector3d d = measured[Joint::Pelvis] - measured[Joint::Neck];
    s.set(Joint::Pelvis,
          s[Joint::Neck] + d.normalized() * clampedLength(Joint::Neck, Joint::Neck).second);
  }
  // Shoulders and hips symmetric about the neck and the root.
  for (const auto& [l, r, centre] :
       {std::make_tuple(Joint::LShoulder, Joint::RShoulder, Joint::Neck),
        std::make_tuple(Joint::LHip, Joint::RHip, Joint::Pelvis)}) {
    const Eigen::Vector3d mid = 0.5 * (measured[l] + measured[r]);
    const Eigen::Vector3d half = 0.5 * (measured[l] - measured[r]);
    const auto [lo, hi] = boneLengthRange(l);
    const double w = std::clamp(half.norm(), lo * H, hi * H);
    Eigen::Vector3d offset =
        mid - measured[centre];  // e.g. the shoulders sit a little below the neck
    if (l == Joint::LShoulder) {
      const Eigen::Vector3d up = (s[Joint::Neck] - s[Joint::Pelvis]).normalized();
      const double along = offset.dot(up);
      offset += (std::clamp(along, -kMaxShoulderDrop * H, kMaxShoulderRise * H) - along) * up;
    }
    s.set(l, s[centre] + offset + half.normalized() * w);
    s.set(r, s[centre] + offset - half.normalized() * w);
  }
  const Joint chains[4][3] = {{Joint::LShoulder, Joint::LElbow, Joint::LWrist},
                              {Joint::RShoulder, Joint::RElbow, Joint::RWrist},
                              {Joint::LHip, Joint::LKnee, Joint::LAnkle},
                              {Joint::RHip, Joint::RKnee, Joint::RAnkle}};
  for (int c = 0; c < 4; c += 2) {
    double lengths[3] = {0, 0, 0};
    for (int k = 1; k < 3; ++k) {
      const auto [raw, len] = clampedLength(chains[c][k], chains[c + 1][k]);
      const auto [lo, hi] = boneLengthRange(chains[c][k]);
      if (raw < kMinLengthOfRange * lo * H || raw > kMaxLengthOfRange * hi * H) {
        out.reason = std::string("implausible ") + jointName(chains[c][k]) + " bone length " +
                     std::to_string(raw) + " m";
        return out;
      }
      lengths[k] = len;
    }
    // The legs: the whole leg's length is well measured (hip junction to ankle), the knee's place
    // along it is not (a straight leg has no corner, and the 2D knee follows the 2D hip, which the
    // rectangle constraint puts low). Thigh and shin share it in the Drillis & Contini ratio.
    if (c == 2) {
      const double leg = lengths[1] + lengths[2];
      lengths[1] = kThighShareOfLeg * leg;
      lengths[2] = leg - lengths[1];
    }
    for (int k = 1; k < 3; ++k)
      for (int side = 0; side < 2; ++side)
        place(chains[c + side][k - 1], chains[c + side][k], lengths[k]);
  }
  // Sanity of the result: an upright body with its head at the top of the voxels and a foot on the
  // floor. A wrong 2D skeleton gives something else; the frame is then refused.
  double top = -1e9;
  for (const VoxelPoint& v : cloud) top = std::max(top, static_cast<double>(v.z));
  if (const Refusal standing = standingPoseRefusal(s, H, limits)) {
    out.reason = standing.detail;
    out.check = standing.check;
    return out;
  }
  if (s[Joint::Head].z() < top - kMaxHeadBelowTop * H) {
    out.reason = "the head is not at the top of the voxels";
    return out;
  }
  out.model = BodyModel::fromSkeleton(s);
  // The subject's radii, robustly: for a solid cylinder the median distance of its voxels to the
  // axis is r / sqrt(2); voxels of other parts or of the visual hull's phantom volume only add a
  // tail.
  for (int p = 1; p <= kNumParts; ++p) {
    const BodyPart part = static_cast<BodyPart>(p);
    Eigen::Vector3d a, b;
    out.model.axis(part, s, a, b);
    const Eigen::Vector3d d = b - a;
    std::vector<double> dist;
    for (const auto& q : parts.of(part)) {
      const double t = (q - a).dot(d) / std::max(d.squaredNorm(), 1e-12);
      if (t < kRadiusSpanLo || t > kRadiusSpanHi) continue;
      dist.push_back((q - (a + t * d)).norm());
    }
    Cylinder& cyl = out.model.cylinder(part);
    if (dist.size() > 5) {
      std::nth_element(dist.begin(), dist.begin() + dist.size() / 2, dist.end());
      cyl.radius = std::clamp(std::sqrt(2.0) * dist[dist.size() / 2],
                              kMinRadiusOfPrior * cyl.radius, kMaxRadiusOfPrior * cyl.radius);
    }
  }
  out.ok = true;
  return out;
}

}  // namespace voxcap

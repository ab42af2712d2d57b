#include "voxcap/fitting/articulated_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace voxcap {
namespace {

// Blocks of three: root translation, whole-body turn, head, the eight limb segments' turns, and
// each shoulder's slide (used along the torso's axis only; shoulder_slide_weight).
constexpr int kParams = 39;
constexpr int kSlideColumn = 33;  // the left shoulder's slide; the right one's follows
using Params = Eigen::Matrix<double, kParams, 1>;

struct Rigid {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d operator()(const Eigen::Vector3d& x) const { return R * x + t; }
  // This motion after `inner`.
  Rigid after(const Rigid& inner) const { return {R * inner.R, R * inner.t + t}; }
};

// Rotation by the rotation vector w about `pivot`.
Rigid about(const Eigen::Vector3d& w, const Eigen::Vector3d& pivot) {
  Rigid m;
  const double angle = w.norm();
  if (angle > 1e-12) m.R = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  m.t = pivot - m.R * pivot;
  return m;
}

// The part whose motion a joint follows: the one it ends (the elbow ends the upper arm); the torso
// carries the neck, pelvis, shoulders (each then shifted by its slide) and hips.
BodyPart carrier(Joint j) {
  switch (j) {
    case Joint::Head:
      return BodyPart::Head;
    case Joint::LElbow:
      return BodyPart::LUpperArm;
    case Joint::RElbow:
      return BodyPart::RUpperArm;
    case Joint::LWrist:
      return BodyPart::LLowerArm;
    case Joint::RWrist:
      return BodyPart::RLowerArm;
    case Joint::LKnee:
      return BodyPart::LUpperLeg;
    case Joint::RKnee:
      return BodyPart::RUpperLeg;
    case Joint::LAnkle:
      return BodyPart::LLowerLeg;
    case Joint::RAnkle:
      return BodyPart::RLowerLeg;
    default:
      return BodyPart::Torso;
  }
}

// Each part's motion (index: part id - 1), and each shoulder's slide after the whole body's motion.
struct Motions {
  std::array<Rigid, kNumParts> part;
  std::array<Eigen::Vector3d, 2> shoulder_shift{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Rigid& operator[](std::size_t i) { return part[i]; }
  const Rigid& operator[](std::size_t i) const { return part[i]; }
};

// An arm's slide: its block's share along the torso's axis (unit).
Eigen::Vector3d slideOf(const Params& p, int arm, const Eigen::Vector3d& axis) {
  return p.segment<3>(kSlideColumn + 3 * arm).dot(axis) * axis;
}

Motions partMotions(const Params& p, const Skeleton& pose) {
  Motions m;
  Rigid global = about(p.segment<3>(3), pose[Joint::Pelvis]);
  global.t += p.segment<3>(0);
  m[idx(BodyPart::Torso) - 1] = global;
  m[idx(BodyPart::Head) - 1] = global.after(about(p.segment<3>(6), pose[Joint::Neck]));
  const Eigen::Vector3d axis = (pose[Joint::Neck] - pose[Joint::Pelvis]).normalized();
  for (int i = 0; i < 4; ++i) {
    const LimbChain& c = kLimbChains[i];
    Rigid slide;
    if (i < 2) {
      slide.t = slideOf(p, i, axis);
      m.shoulder_shift[i] = global.R * slide.t;
    }
    const Rigid upper = global.after(slide.after(about(p.segment<3>(9 + 6 * i), pose[c.a])));
    m[idx(c.upper) - 1] = upper;
    m[idx(c.lower) - 1] = upper.after(about(p.segment<3>(12 + 6 * i), pose[c.b]));
  }
  return m;
}

Skeleton movedPose(const Skeleton& pose, const Motions& m) {
  Skeleton out = pose;
  for (int j = 0; j < kNumJoints; ++j)
    out.position[j] = m[idx(carrier(static_cast<Joint>(j))) - 1](pose.position[j]);
  out.position[idx(Joint::LShoulder)] += m.shoulder_shift[0];
  out.position[idx(Joint::RShoulder)] += m.shoulder_shift[1];
  return out;
}

constexpr unsigned kAllParts = (1u << kNumParts) - 1;

// The parts parameter k moves (bit i: part id i + 1).
unsigned movedParts(int k) {
  const int block = k / 3;
  if (block < 2) return kAllParts;
  if (block == 2) return 1u << (idx(BodyPart::Head) - 1);
  if (k >= kSlideColumn) {
    const LimbChain& arm = kLimbChains[(k - kSlideColumn) / 3];
    return 1u << (idx(arm.upper) - 1) | 1u << (idx(arm.lower) - 1);
  }
  const LimbChain& c = kLimbChains[(block - 3) / 2];
  const unsigned lower = 1u << (idx(c.lower) - 1);
  return (block - 3) % 2 == 0 ? (lower | 1u << (idx(c.upper) - 1)) : lower;
}

const std::vector<Ray> kNoRays;

// The forward-difference step of the Jacobian (metres or radians), and how far it can move any
// point of a part it moves: a turn of kStep about a joint moves a point L metres away by kStep * L,
// and no part reaches 2.5 m from the joint it turns about.
constexpr double kStep = 1e-3;
// A shoulder slides no more than this per iteration, metres.
constexpr double kMaxSlideStep = 0.02;
// Where a shoulder rests below the neck along the torso's axis, in spine lengths: the standing
// template's (BodyDimensions::fromHeight, procedural_motion.h: 0.015 and 0.285 of the height).
constexpr double kShoulderDropPerSpine = 0.015 / 0.285;
constexpr double kJacobianReach = kStep * 2.5;

// The most one iteration may move parameter block b: the root 5 cm, a shoulder's slide
// kMaxSlideStep, a turn 0.3 rad (about 17 degrees).
double stepCap(int block) {
  if (block == 0) return 0.05;
  return 3 * block >= kSlideColumn ? kMaxSlideStep : 0.3;
}

// How far a ray passes outside a part's capsule (0 when it crosses it).
double rayGap(const PartSolid& capsule, const Ray& ray) {
  return std::max(
      0.0, segmentRayDistance(capsule.start, capsule.start + capsule.along, ray) - capsule.radius);
}

// An item's distance to its nearest part, capped at `reach`; `distance(q)`: to part q. `which`:
// that part, or -1 when none is nearer than `reach`. `beyond(q, best)`: true only where part q is
// known to be farther than `best` (a bound, cheaper than the distance; parts it passes over cannot
// be the nearest, so the result is the same). No distance is below 0, so the search stops at the
// first part that reaches it: the part the full search would also keep.
template <typename Distance, typename Beyond>
double nearestPart(double reach, Distance distance, Beyond beyond, int* which = nullptr) {
  double best = reach;
  int part = -1;
  for (int q = 0; q < kNumParts && best > 0; ++q) {
    if (beyond(q, best)) continue;
    const double d = distance(q);
    if (d < best) best = d, part = q;
  }
  if (which) *which = part;
  return best;
}

// For the Jacobian's columns: which parts can decide each item's residual (a voxel's or a ray's
// nearest part, capped at the reach) when the parts move by at most kJacobianReach. Distances to a
// capsule change by no more than its points move, so only the parts q with
//   d_q - kJacobianReach < min(reach, d_nearest + kJacobianReach)
// can be the nearest after the move; an item none of whose candidates moves keeps its residual.
// Exact, and a column then costs a few distances per item instead of one per part (or none).
class Candidates {
 public:
  void build(const std::vector<double>& dist, std::size_t n, double reach) {
    parts_.assign(n * kNumParts, 0);
    count_.assign(n, 0);
    mask_.assign(n, 0u);
    for (auto& l : items_) l.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const double* d = &dist[i * kNumParts];
      const double nearest = *std::min_element(d, d + kNumParts);
      const double bound = std::min(reach, nearest + kJacobianReach);
      for (int q = 0; q < kNumParts; ++q)
        if (d[q] - kJacobianReach < bound) {
          parts_[i * kNumParts + count_[i]++] = static_cast<std::uint8_t>(q);
          mask_[i] |= 1u << q;
          items_[q].push_back(static_cast<int>(i));
        }
    }
  }
  // Calls set(i, min(reach, min over i's candidates q of (moved q ? moved_distance(i, q) : dist)))
  // for every item with a moved candidate (each once).
  template <typename MovedDistance, typename Set>
  void visit(unsigned moved, const std::vector<double>& dist, double reach,
             MovedDistance moved_distance, Set set) const {
    auto one = [&](std::size_t i) {
      double best = reach;
      for (int j = 0; j < count_[i]; ++j) {
        const int q = parts_[i * kNumParts + j];
        best = std::min(best, moved >> q & 1u ? moved_distance(i, q) : dist[i * kNumParts + q]);
      }
      set(i, best);
    };
    if (moved == kAllParts) {
      for (std::size_t i = 0; i < count_.size(); ++i)
        if (count_[i]) one(i);
      return;
    }
    // Items on several moved parts' lists are visited once: by the first moved part they list.
    for (int q = 0; q < kNumParts; ++q) {
      if (!(moved >> q & 1u)) continue;
      const unsigned earlier = moved & ((1u << q) - 1u);
      for (int i : items_[q])
        if (!(mask_[i] & earlier)) one(static_cast<std::size_t>(i));
    }
  }

 private:
  std::vector<std::uint8_t> parts_, count_;
  std::vector<unsigned> mask_;
  std::array<std::vector<int>, kNumParts> items_;
};

// One row of the Jacobian at theta = 0, for a residual that depends on a point x moving with one
// part, through its gradient g with respect to x. Every parameter moves x by a translation or by a
// turn w about a pivot c (x -> x + w x (x - c) to first order: the part and all its ancestors turn
// about their own joints), so the row holds g in the translation's three columns and
// (x - c) x g in each turn's (d/dw of g . (w x (x - c))). At most five blocks of three columns:
// translation, whole-body turn, the head's or the limb segments' turns, and an arm's shoulder
// slide (g's share along the torso's axis, the only way a slide moves).
struct RowBlocks {
  int count = 0;
  std::array<int, 5> column{};
  std::array<Eigen::Vector3d, 5> value;
};

// A model surface point: its part, where along the part's axis (0..1), and its direction around it
// in the part's own frame (carried by the part's rotation).
struct SurfaceSample {
  int part;
  double t, c, s;
};

// The cosine between a bone and a direction: the bone's share along it (0 for a null one).
double share(const Eigen::Vector3d& bone, const Eigen::Vector3d& direction) {
  const double norms = bone.norm() * direction.norm();
  return norms > 1e-12 ? bone.dot(direction) / norms : 0.0;
}

// kLimbChains' arms and legs.
const LimbChain* const kArms = kLimbChains;
const LimbChain* const kLegs = kLimbChains + 2;

// The hinge rows (ArticulatedFitOptions::hinge_weight), four of them, written from `out` on:
// knees bent forwards and hanging elbows bent backwards. The shin's share ahead of the thigh's
// line, "ahead" being thigh x left whatever way the thigh points, and the forearm's share behind
// the upper arm's line, weighed by how far the upper arm hangs down (joint_limits.h). Returns the
// row after the last.
double* hingeResiduals(const Skeleton& pose, const Eigen::Vector3d& left,
                       const ArticulatedFitOptions& o, double* out) {
  const double w = std::sqrt(o.hinge_weight);
  for (int i = 0; i < 2; ++i) {
    const LimbChain& leg = kLegs[i];
    const Eigen::Vector3d ahead = (pose[leg.b] - pose[leg.a]).cross(left);
    *out++ = w * std::max(0.0, share(pose[leg.c] - pose[leg.b], ahead) - o.hinge_margin);
  }
  const Eigen::Vector3d up = (pose[Joint::Neck] - pose[Joint::Pelvis]).normalized();
  const Eigen::Vector3d forward = left.cross(up);
  for (int i = 0; i < 2; ++i) {
    const LimbChain& arm = kArms[i];
    const Eigen::Vector3d upper = (pose[arm.b] - pose[arm.a]).normalized();
    const double hanging = std::max(0.0, -upper.dot(up));
    const Eigen::Vector3d ahead = forward - forward.dot(upper) * upper;
    *out++ = w * hanging * std::max(0.0, -share(pose[arm.c] - pose[arm.b], ahead) - o.hinge_margin);
  }
  return out;
}

// The knee-plane rows (ArticulatedFitOptions::knee_plane_weight), two: each shin's share along
// `left` made square to its thigh. Returns the row after the last.
double* kneePlaneResiduals(const Skeleton& pose, const Eigen::Vector3d& left,
                           const ArticulatedFitOptions& o, double* out) {
  const double w = std::sqrt(o.knee_plane_weight);
  for (int i = 0; i < 2; ++i) {
    const LimbChain& leg = kLegs[i];
    const Eigen::Vector3d thigh = (pose[leg.b] - pose[leg.a]).normalized();
    const Eigen::Vector3d across = left - left.dot(thigh) * thigh;
    const Eigen::Vector3d shin = pose[leg.c] - pose[leg.b];
    const double norms = across.norm() * shin.norm();
    // share(shin, across) in all but the rounding: the weight goes in before the division.
    *out++ = norms > 1e-12 ? w * shin.dot(across) / norms : 0.0;
  }
  return out;
}

class Problem {
 public:
  Problem(const std::vector<Eigen::Vector3f>& voxels, const DistanceField& field,
          const BodyModel& model, const ArticulatedFitOptions& o, const std::vector<Ray>& rays)
      : field_(field), model_(model), o_(o), rays_(o.silhouette_weight > 0 ? rays : kNoRays) {
    const std::size_t stride =
        std::max<std::size_t>(1, (voxels.size() + o.max_voxels - 1) / std::max(1, o.max_voxels));
    for (std::size_t i = 0; i < voxels.size(); i += stride)
      voxels_.push_back(voxels[i].cast<double>());
  }

  // Linearise at `pose`, `twist` radians turned about the torso axis since the fit began.
  void setPose(const Skeleton& pose, double twist) {
    pose_ = pose;
    twist_ = twist;
    torso_axis_ = (pose[Joint::Neck] - pose[Joint::Pelvis]).normalized();
    samples_.clear();
    for (int p = 0; p < kNumParts; ++p) {
      Eigen::Vector3d a, b;
      model_.axis(partAt(p), pose, a, b);
      const Eigen::Vector3d u = (b - a).normalized();
      v_[p] = u.unitOrthogonal();
      w_[p] = u.cross(v_[p]);
      const double len = (b - a).norm(), r = model_.cylinder(partAt(p)).radius;
      if (!(len > 1e-9) || !std::isfinite(r)) continue;
      const int rings = std::max(2, static_cast<int>(std::ceil(len / o_.spacing)) + 1);
      const int around = std::max(6, static_cast<int>(std::ceil(2 * M_PI * r / o_.spacing)));
      for (int i = 0; i < rings; ++i)
        for (int k = 0; k < around; ++k) {
          const double angle = 2 * M_PI * k / around;
          samples_.push_back(
              {p, static_cast<double>(i) / (rings - 1), std::cos(angle), std::sin(angle)});
        }
    }
    // Axis points of the arms, which may not sink deep into the torso.
    axis_.clear();
    for (BodyPart part :
         {BodyPart::LUpperArm, BodyPart::RUpperArm, BodyPart::LLowerArm, BodyPart::RLowerArm}) {
      const bool upper = part == BodyPart::LUpperArm || part == BodyPart::RUpperArm;
      for (int i = 0; i < 6; ++i)
        axis_.push_back({idx(part) - 1, upper ? 0.4 + 0.12 * i : 0.2 * i, 0, 0});
    }
    ws_ = std::sqrt(o_.silhouette_weight / std::max<std::size_t>(1, rays_.size()));
    wv_ = std::sqrt(o_.voxel_weight / std::max<std::size_t>(1, voxels_.size()));
    wm_ = std::sqrt(o_.model_weight / std::max<std::size_t>(1, samples_.size()));
    wp_ = std::sqrt(o_.penetration_weight / std::max<std::size_t>(1, axis_.size()));
    setTurns();
    if (o_.analytic_jacobian) return;
    // For the forward-difference columns: each voxel's and each ray's distance to every part at
    // this pose, for the parts a step leaves.
    dist_.resize(voxels_.size() * kNumParts);
    ray_dist_.resize(rays_.size() * kNumParts);
    for (int p = 0; p < kNumParts; ++p) {
      const PartSolid capsule = model_.solid(partAt(p), pose);
      for (std::size_t i = 0; i < voxels_.size(); ++i)
        dist_[i * kNumParts + p] = capsule.distance(voxels_[i]);
      for (std::size_t k = 0; k < rays_.size(); ++k)
        ray_dist_[k * kNumParts + p] = rayGap(capsule, rays_[k]);
    }
    voxel_candidates_.build(dist_, voxels_.size(), o_.voxel_reach);
    ray_candidates_.build(ray_dist_, rays_.size(), o_.silhouette_reach);
    residuals(Params::Zero(), r0_);
  }

  // After an accepted increment p (the analytic Jacobian's iterations): the pose p gives becomes
  // the linearisation point, each part's sample frame turning with the part, so that residuals at
  // zero here are residuals(p) there, bit for bit. The trial's evaluation is then reused for the
  // next linearisation instead of made again. Returns that pose (what apply(p) gives).
  const Skeleton& advance(const Params& p) {
    const Motions m = partMotions(p, pose_);
    twist_ += twistOf(p);
    pose_ = movedPose(pose_, m);
    for (int q = 0; q < kNumParts; ++q) {
      v_[q] = m[q].R * v_[q];
      w_[q] = m[q].R * w_[q];
    }
    torso_axis_ = (pose_[Joint::Neck] - pose_[Joint::Pelvis]).normalized();
    setTurns();
    return pose_;
  }

  std::size_t size() const { return voxels_.size() + samples_.size() + rays_.size() + tailSize(); }
  double twistOf(const Params& p) const { return p.segment<3>(3).dot(torso_axis_); }
  const Eigen::VectorXd& r0() const { return r0_; }

  // Residuals after the increment p, every part recomputed. Rows: voxels, model samples, rays,
  // then the few of tailResiduals. For one forward-difference column, `moved` is the parts its step
  // (kStep in one parameter) moves, by no more than kJacobianReach: then only the items on a moved
  // part's candidate list can change, and only through their candidate parts (Candidates); the rest
  // keep their r0 values. `found` (full evaluations, for linearise): each voxel's and ray's nearest
  // part, and each model sample's point and distance-field gradient.
  struct Found {
    std::vector<int> nearest;  // voxels, then rays: the nearest part, -1 for none within reach
    std::vector<Eigen::Vector3d> sample_point, sample_gradient;
  };
  void residuals(const Params& p, Eigen::VectorXd& r, unsigned moved = 0,
                 Found* found = nullptr) const {
    std::vector<int>* nearest = found ? &found->nearest : nullptr;
    const Motions m = partMotions(p, pose_);
    const Skeleton moved_pose = movedPose(pose_, m);
    r.resize(size());
    std::array<Eigen::Vector3d, kNumParts> start, along, v, w;
    const std::array<PartSolid, kNumParts> capsules = model_.solids(moved_pose);
    for (int q = 0; q < kNumParts; ++q) {
      start[q] = capsules[q].start;
      along[q] = capsules[q].along;
      // Turned, then scaled (as advance turns them): so residuals(0) after advance(p) are exactly
      // residuals(p) before it.
      const Eigen::Vector3d turned_v = m[q].R * v_[q], turned_w = m[q].R * w_[q];
      v[q] = turned_v * capsules[q].radius;
      w[q] = turned_w * capsules[q].radius;
    }
    // Each part's bounding sphere (centre of its axis; half its length plus its radius): a point
    // or a line farther than `bound` from the centre is at least that much less `bound` from the
    // part.
    std::array<Eigen::Vector3d, kNumParts> centre;
    std::array<double, kNumParts> bound;
    for (int q = 0; q < kNumParts; ++q) {
      centre[q] = capsules[q].start + 0.5 * capsules[q].along;
      bound[q] = 0.5 * capsules[q].len + capsules[q].radius;
    }
    auto beyondSphere = [&](int q, double best, double squared_distance) {
      return squared_distance > (best + bound[q]) * (best + bound[q]);
    };
    const bool partial = moved != 0;  // a column: after setPose, so r0_ is this pose's
    if (partial) r = r0_;
    if (found) {
      found->nearest.assign(voxels_.size() + rays_.size(), -1);
      found->sample_point.resize(samples_.size());
      found->sample_gradient.resize(samples_.size());
    }
    if (partial) {
      voxel_candidates_.visit(
          moved, dist_, o_.voxel_reach,
          [&](std::size_t i, int q) { return capsules[q].distance(voxels_[i]); },
          [&](std::size_t i, double best) { r[i] = wv_ * best; });
    } else {
      for (std::size_t i = 0; i < voxels_.size(); ++i)
        r[i] = wv_ * nearestPart(
                         o_.voxel_reach, [&](int q) { return capsules[q].distance(voxels_[i]); },
                         [&](int q, double best) {
                           return beyondSphere(q, best, (voxels_[i] - centre[q]).squaredNorm());
                         },
                         nearest ? &(*nearest)[i] : nullptr);
    }
    const std::size_t n = voxels_.size();
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      const SurfaceSample& s = samples_[k];
      if (partial && !(moved >> s.part & 1u)) {
        r[n + k] = r0_[n + k];
        continue;
      }
      const Eigen::Vector3d x =
          start[s.part] + s.t * along[s.part] + s.c * v[s.part] + s.s * w[s.part];
      // Outside the carved volume there are no voxels to be near: no evidence either way.
      if (outside(x)) {
        r[n + k] = 0.0;
        if (found) found->sample_point[k] = x, found->sample_gradient[k].setZero();
        continue;
      }
      r[n + k] = wm_ * std::min(o_.model_reach,
                                field_.distance(x, found ? &found->sample_gradient[k] : nullptr));
      if (found) found->sample_point[k] = x;
    }
    // Silhouettes: every ray is to cross some part of the model (silhouette_rays.h).
    const std::size_t n2 = n + samples_.size();
    if (partial) {
      ray_candidates_.visit(
          moved, ray_dist_, o_.silhouette_reach,
          [&](std::size_t k, int q) { return rayGap(capsules[q], rays_[k]); },
          [&](std::size_t k, double best) { r[n2 + k] = ws_ * best; });
    } else {
      for (std::size_t k = 0; k < rays_.size(); ++k)
        r[n2 + k] =
            ws_ * nearestPart(
                      o_.silhouette_reach, [&](int q) { return rayGap(capsules[q], rays_[k]); },
                      [&](int q, double best) {
                        const Eigen::Vector3d w =
                            centre[q] - rays_[k].origin;  // its line's distance from the centre
                        const double along = w.dot(rays_[k].direction);
                        return beyondSphere(q, best, w.squaredNorm() - along * along);
                      },
                      nearest ? &(*nearest)[n + k] : nullptr);
    }
    tailResiduals(p, moved_pose, capsules, &r[n2 + rays_.size()]);
  }

  // The analytic linearisation at theta = 0: returns the cost E and sets A = J^T J, g = J^T r.
  // Voxel, sample and ray rows each depend on one point of one part (RowBlocks); a voxel's
  // residual moves as its nearest capsule does (gradient: minus the capsule distance's at the
  // voxel), a sample's by the distance field's gradient, a ray's as the nearest part's closest axis
  // point does. The rest (tailResiduals: a few dozen rows) by forward differences. `r` and `found`:
  // the full residuals at this pose (residuals(0, r, 0, &found), or those of the accepted increment
  // before advance).
  double linearise(const Eigen::VectorXd& r, const Found& found,
                   Eigen::Matrix<double, kParams, kParams>& A, Params& g) const {
    const std::vector<int>& nearest = found.nearest;
    A.setZero();
    g.setZero();
    auto add = [&](int part, const Eigen::Vector3d& x, const Eigen::Vector3d& gradient,
                   double residual) {
      RowBlocks row;
      row.column[0] = 0;
      row.value[0] = gradient;
      row.count = 1;
      for (const Turn& turn : turns_[part]) {
        row.column[row.count] = turn.column;
        row.value[row.count++] = (x - turn.pivot).cross(gradient);
      }
      if (slides_[part] >= 0) {  // a translation along the torso's axis only
        row.column[row.count] = slides_[part];
        row.value[row.count++] = torso_axis_.dot(gradient) * torso_axis_;
      }
      for (int a = 0; a < row.count; ++a) {
        g.segment<3>(row.column[a]) += residual * row.value[a];
        for (int b = a; b < row.count; ++b)
          A.block<3, 3>(row.column[a], row.column[b]) += row.value[a] * row.value[b].transpose();
      }
    };
    const std::size_t n = voxels_.size(), n2 = n + samples_.size();
    const std::array<PartSolid, kNumParts> capsules = model_.solids(pose_);
    for (std::size_t i = 0; i < n; ++i) {
      const int q = nearest[i];
      if (q < 0 || !(r[i] > 0)) continue;  // beyond the reach, or inside a part: flat
      add(q, voxels_[i], -wv_ * capsules[q].gradient(voxels_[i]), r[i]);
    }
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      if (!(r[n + k] > 0) || r[n + k] >= wm_ * o_.model_reach)
        continue;  // on the voxels, capped, or outside the volume
      add(samples_[k].part, found.sample_point[k], wm_ * found.sample_gradient[k], r[n + k]);
    }
    for (std::size_t k = 0; k < rays_.size(); ++k) {
      const int q = nearest[n + k];
      if (q < 0 || !(r[n2 + k] > 0)) continue;  // beyond the reach, or crossing a part
      Eigen::Vector3d closest, away;
      segmentRayDistance(capsules[q].start, capsules[q].start + capsules[q].along, rays_[k],
                         &closest, &away);
      add(q, closest, ws_ * away, r[n2 + k]);
    }
    // The tail by forward differences: a few partMotions each.
    Eigen::Matrix<double, Eigen::Dynamic, kParams> Jt(tailSize(), kParams);
    Eigen::VectorXd t0(tailSize()), t1(tailSize());
    const std::size_t tail = n2 + rays_.size();
    t0 = r.segment(tail, tailSize());
    for (int k = 0; k < kParams; ++k) {
      Params p = Params::Zero();
      p[k] = kStep;
      const Motions m = partMotions(p, pose_);
      const Skeleton moved_pose = movedPose(pose_, m);
      tailResiduals(p, moved_pose, model_.solids(moved_pose), t1.data());
      Jt.col(k) = (t1 - t0) / kStep;
    }
    for (int i = 0; i < 4; ++i)
      if (o_.held_chains >> i & 1u) Jt.middleCols<6>(9 + 6 * i).setZero();
    for (int i = 0; i < 2; ++i)
      if (!slides(i)) Jt.middleCols<3>(kSlideColumn + 3 * i).setZero();
    A.noalias() += Jt.transpose() * Jt;
    g.noalias() += Jt.transpose() * t0;
    // Mirror the upper triangle (blocks were added above the diagonal only).
    for (int i = 0; i < kParams; ++i)
      for (int j = 0; j < i; ++j) A(i, j) = A(j, i);
    return r.squaredNorm();
  }

  bool outside(const Eigen::Vector3d& x) const {
    if (!o_.volume.valid()) return false;
    const bool below = x.z() < o_.volume.min.z() && !o_.floor;
    return below || (x.head<2>().array() < o_.volume.min.head<2>().array()).any() ||
           (x.array() > o_.volume.max.array()).any();
  }

  Skeleton apply(const Params& p) const { return movedPose(pose_, partMotions(p, pose_)); }

  // Whether arm i's shoulder may slide this fit.
  bool slides(int arm) const {
    return o_.shoulder_slide_weight > 0 && !(o_.held_chains >> arm & 1u);
  }

 private:
  // The hinge, knee-plane and arm prior rows only with their weights set: the other rows' sums
  // then stay as they were.
  std::size_t tailSize() const {
    return axis_.size() + 3 + (o_.hinge_weight > 0 ? 4 : 0) + (o_.knee_plane_weight > 0 ? 2 : 0) +
           (priorOn() ? 2 : 0) + (o_.shoulder_slide_weight > 0 ? 2 : 0);
  }

  // Each shoulder's height along the torso's axis from where the template's shoulders sit below
  // the neck (BodyDimensions: the drop in spine lengths), as a spring: a raised arm lifts its
  // shoulder a few centimetres, and without the spring nothing holds the shoulder on the trunk.
  double* slideResiduals(const Skeleton& pose, double* out) const {
    const Eigen::Vector3d spine = pose[Joint::Neck] - pose[Joint::Pelvis];
    const double length = spine.norm();
    const Eigen::Vector3d axis = spine / std::max(1e-12, length);
    const double rest = -kShoulderDropPerSpine * length;
    const double w = std::sqrt(o_.shoulder_slide_weight);
    for (Joint sh : {Joint::LShoulder, Joint::RShoulder})
      *out++ = w * ((pose[sh] - pose[Joint::Neck]).dot(axis) - rest);
    return out;
  }

  bool priorOn() const { return o_.arm_prior && o_.arm_prior_weight > 0; }

  // The prior's rows, one per arm: its distance to the nearest held arm pose, capped. Most
  // forward-difference columns leave an arm's feature as it was, so recent answers are kept.
  double* priorResiduals(const Skeleton& pose, double* out) const {
    const double w = std::sqrt(o_.arm_prior_weight);
    const std::array<ArmFeature, 2> f = armFeatures(pose);
    for (int i = 0; i < 2; ++i) {
      double d = o_.arm_prior_reach;
      if (f[i].allFinite()) {
        PriorCache& cache = prior_cache_[i];
        int hit = -1;
        for (int k = 0; k < PriorCache::kSize; ++k)
          if (cache.valid[k] && cache.feature[k] == f[i]) hit = k;
        if (hit < 0) {
          hit = cache.next;
          cache.next = (cache.next + 1) % PriorCache::kSize;
          cache.feature[hit] = f[i];
          cache.distance[hit] = o_.arm_prior->distance(f[i]);
          cache.valid[hit] = true;
        }
        d = std::min(d, cache.distance[hit]);
      }
      *out++ = w * d;
    }
    return out;
  }

  // The turns and slides each part follows at pose_, for the analytic rows (RowBlocks); held
  // limbs' left out.
  void setTurns() {
    slides_.fill(-1);
    for (int i = 0; i < 2; ++i)
      if (slides(i))
        for (BodyPart part : {kLimbChains[i].upper, kLimbChains[i].lower})
          slides_[idx(part) - 1] = kSlideColumn + 3 * i;
    for (int q = 0; q < kNumParts; ++q) turns_[q].clear();
    for (int q = 0; q < kNumParts; ++q) turns_[q].push_back({3, pose_[Joint::Pelvis]});
    turns_[idx(BodyPart::Head) - 1].push_back({6, pose_[Joint::Neck]});
    for (int i = 0; i < 4; ++i) {
      if (o_.held_chains >> i & 1u) continue;
      const LimbChain& c = kLimbChains[i];
      for (BodyPart part : {c.upper, c.lower})
        turns_[idx(part) - 1].push_back({9 + 6 * i, pose_[c.a]});
      turns_[idx(c.lower) - 1].push_back({12 + 6 * i, pose_[c.b]});
    }
  }

  // The rows after the rays, at the increment p (its moved pose and capsules given):
  // penetration, crossed legs, knees and elbows bent the wrong way, the arms' prior, and twist.
  void tailResiduals(const Params& p, const Skeleton& moved_pose,
                     const std::array<PartSolid, kNumParts>& capsules, double* out) const {
    // Penetration: an arm's axis closer to the torso's axis than `penetration` torso radii.
    const PartSolid& torso = capsules[idx(BodyPart::Torso) - 1];
    const double limit = o_.penetration * model_.cylinder(BodyPart::Torso).radius;
    for (std::size_t k = 0; k < axis_.size(); ++k) {
      const PartSolid& arm = capsules[axis_[k].part];
      const Eigen::Vector3d x = arm.start + axis_[k].t * arm.along;
      const double t = std::clamp(
          (x - torso.start).dot(torso.along) / std::max(1e-12, torso.along.squaredNorm()), 0.0,
          1.0);
      *out++ = wp_ * std::max(0.0, limit - (x - (torso.start + t * torso.along)).norm());
    }
    // Crossed legs: the left knee (ankle) more than a margin over on the right knee's (ankle's)
    // side of the body, measured along the hips. Two legs side by side fit their voxels as well
    // swapped as not; feet set down on one line cross a little, which is allowed.
    const Eigen::Vector3d left = (moved_pose[Joint::LHip] - moved_pose[Joint::RHip]).normalized();
    const double wc = std::sqrt(o_.crossing_weight);
    auto crossing = [&](Joint l, Joint r) {
      return std::max(0.0, -(moved_pose[l] - moved_pose[r]).dot(left) - o_.crossing_margin);
    };
    *out++ = wc * crossing(Joint::LKnee, Joint::RKnee);
    *out++ = wc * crossing(Joint::LAnkle, Joint::RAnkle);
    if (o_.hinge_weight > 0) out = hingeResiduals(moved_pose, left, o_, out);
    if (o_.knee_plane_weight > 0) out = kneePlaneResiduals(moved_pose, left, o_, out);
    if (priorOn()) out = priorResiduals(moved_pose, out);
    if (o_.shoulder_slide_weight > 0) out = slideResiduals(moved_pose, out);
    // The whole body's turn about the torso axis: a round torso hardly tells it, and the legs
    // follow any turn of the hips, so left free it drifts.
    *out = std::sqrt(o_.twist_weight) * (twist_ + twistOf(p));
  }

  struct Turn {
    int column;
    Eigen::Vector3d pivot;
  };

  const DistanceField& field_;
  const BodyModel& model_;
  ArticulatedFitOptions o_;
  std::vector<Eigen::Vector3d> voxels_;
  std::vector<SurfaceSample> samples_, axis_;
  std::array<Eigen::Vector3d, kNumParts> v_, w_;
  std::array<std::vector<Turn>, kNumParts> turns_;
  std::array<int, kNumParts> slides_{};  // the slide's first column moving each part, or -1
  std::vector<double> dist_, ray_dist_;
  Candidates voxel_candidates_, ray_candidates_;
  const std::vector<Ray>& rays_;  // the caller's, or none with the term off
  struct PriorCache {
    static constexpr int kSize = 4;
    std::array<ArmFeature, kSize> feature;
    std::array<double, kSize> distance{};
    std::array<bool, kSize> valid{};
    int next = 0;
  };
  mutable std::array<PriorCache, 2> prior_cache_;
  double wv_ = 1, wm_ = 1, wp_ = 1, ws_ = 1, twist_ = 0;
  Eigen::Vector3d torso_axis_ = Eigen::Vector3d::UnitZ();
  Skeleton pose_;
  Eigen::VectorXd r0_;
};

}  // namespace

FitVoxels fitVoxels(const LabelledCloud& cloud) {
  FitVoxels out;
  out.all.reserve(cloud.size());
  for (const VoxelPoint& v : cloud) {
    out.all.emplace_back(v.x, v.y, v.z);
    if (static_cast<VoxelClass>(v.voxel_class) != VoxelClass::Interior)
      out.boundary.push_back(out.all.back());
  }
  return out;
}

ArticulatedFit fitArticulated(const std::vector<Eigen::Vector3f>& voxels,
                              const DistanceField& field, const BodyModel& model, Skeleton& pose,
                              const ArticulatedFitOptions& options, const std::vector<Ray>& rays) {
  ArticulatedFit out;
  if (voxels.size() < 20 || field.empty() || !pose.complete()) return out;
  Problem problem(voxels, field, model, options, rays);
  const double h = kStep;
  double lambda = 1e-3, twist = 0;
  Eigen::VectorXd r, r_trial;
  Problem::Found found, found_trial;
  Eigen::MatrixXd J;
  if (options.analytic_jacobian) {
    problem.setPose(pose, twist);
    problem.residuals(Params::Zero(), r, 0, &found);
  }
  for (int it = 0; it < options.iterations; ++it) {
    Eigen::Matrix<double, kParams, kParams> A;
    Params g;
    double cost0;
    if (options.analytic_jacobian) {
      cost0 = problem.linearise(r, found, A, g);
    } else {
      problem.setPose(pose, twist);
      const Eigen::VectorXd& r0 = problem.r0();
      cost0 = r0.squaredNorm();
      J.resize(problem.size(), kParams);
      for (int k = 0; k < kParams; ++k) {
        const bool held = k >= kSlideColumn ? !problem.slides((k - kSlideColumn) / 3)
                                            : k >= 9 && (options.held_chains >> ((k - 9) / 6) & 1u);
        if (held) {
          J.col(k).setZero();  // a held limb, or a shoulder that does not slide: no step
          continue;
        }
        Params p = Params::Zero();
        p[k] = h;
        problem.residuals(p, r, movedParts(k));
        J.col(k) = (r - r0) / h;
      }
      A = J.transpose() * J;
      g = J.transpose() * r0;
    }
    if (it == 0) out.cost_before = out.cost_after = cost0;
    // Up to 8 tries, the damping growing tenfold each: from the floor of 1e-6, fewer tries leave it
    // near a Gauss-Newton step, and a long fit over rough ground could stop early.
    bool accepted = false;
    for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
      Eigen::Matrix<double, kParams, kParams> H = A;
      H.diagonal() += lambda * A.diagonal() + Params::Constant(1e-9);
      // Without the shoulders' slides their columns are zero: the solve leaves them out, so that
      // the other 33 come out as without those columns at all.
      Params step = Params::Zero();
      if (options.shoulder_slide_weight > 0)
        step = -H.ldlt().solve(g);
      else
        step.head<kSlideColumn>() =
            -H.topLeftCorner<kSlideColumn, kSlideColumn>().ldlt().solve(g.head<kSlideColumn>());
      // No segment turns more than ~17 degrees, nor the body moves more than 5 cm, per iteration.
      for (int b = 0; b < kParams / 3; ++b) {
        const double norm = step.segment<3>(3 * b).norm(), cap = stepCap(b);
        if (norm > cap) step.segment<3>(3 * b) *= cap / norm;
      }
      if (!step.allFinite()) break;
      problem.residuals(step, r_trial, 0, options.analytic_jacobian ? &found_trial : nullptr);
      const double cost = r_trial.squaredNorm();
      if (cost < cost0) {
        if (options.analytic_jacobian) {  // the problem keeps the pose and twist itself
          pose = problem.advance(step);
          r.swap(r_trial);
          std::swap(found, found_trial);
        } else {  // setPose(pose, twist) at the next iteration
          pose = problem.apply(step);
          twist += problem.twistOf(step);
        }
        out.cost_after = cost;
        out.applied = true;
        ++out.iterations;
        lambda = std::max(1e-6, lambda * 0.3);
        accepted = true;
      } else {
        lambda *= 10;
      }
    }
    if (!accepted) break;
  }
  return out;
}

double hingeCost(const Skeleton& pose, const ArticulatedFitOptions& options) {
  if (!(options.hinge_weight > 0) || !pose.complete()) return 0.0;
  std::array<double, 4> rows{};
  hingeResiduals(pose, (pose[Joint::LHip] - pose[Joint::RHip]).normalized(), options, rows.data());
  double sum = 0;
  for (double r : rows) sum += r * r;
  return sum;
}

double articulatedCost(const std::vector<Eigen::Vector3f>& voxels, const DistanceField& field,
                       const BodyModel& model, const Skeleton& pose,
                       const ArticulatedFitOptions& options, const std::vector<Ray>& rays) {
  if (voxels.size() < 20 || field.empty() || !pose.complete()) return 0.0;
  Problem problem(voxels, field, model, options, rays);
  problem.setPose(pose, 0.0);
  Eigen::VectorXd r;
  problem.residuals(Params::Zero(), r);
  return r.squaredNorm();
}

}  // namespace voxcap

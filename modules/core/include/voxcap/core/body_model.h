#pragma once
// The paper's body model (Sec. 3, Fig. 2): 10 cylinders hung on the 15-joint skeleton.

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "voxcap/core/skeleton.h"

namespace voxcap {

// Body-part ids, used as the `label` of pixels and voxels. 0 means "no part".
enum class BodyPart : int {
  None = 0,
  Head = 1,
  Torso,
  LUpperArm,
  RUpperArm,
  LLowerArm,
  RLowerArm,
  LUpperLeg,
  RUpperLeg,
  LLowerLeg,
  RLowerLeg,
};
constexpr int kNumParts = 10;

inline constexpr int idx(BodyPart p) { return static_cast<int>(p); }
const char* partName(BodyPart p);
// The i-th part, i in [0, kNumParts).
inline BodyPart partAt(int i) { return static_cast<BodyPart>(i + 1); }

// One cylinder: its axis runs from the proximal joint to the distal joint, extended beyond the
// distal end by `distal_extension` metres (the top of the head above its centre, the hand past the
// wrist) and shortened at the proximal end by `proximal_inset` (the head starts above the neck).
struct Cylinder {
  BodyPart part = BodyPart::None;
  Joint proximal = Joint::Pelvis;
  Joint distal = Joint::Pelvis;
  double radius = 0.05;  // metres
  double length = 0.0;   // proximal-to-distal joint distance, metres
  double distal_extension = 0.0;
  double proximal_inset = 0.0;
};

// One part's solid at one pose, its axis worked out once for many distance queries.
struct PartSolid {
  Eigen::Vector3d start, along;  // axis start and start-to-end vector
  double len2 = 0, len = 0, radius = 0;
  // Distance from x to the solid (0 inside): beyond the side surface or past either end.
  double distance(const Eigen::Vector3d& x) const {
    const Offsets o = offsets(x);
    return std::max({o.radial, o.beyond, 0.0});
  }
  // The distance's gradient with respect to x (unit, or zero inside the solid).
  Eigen::Vector3d gradient(const Eigen::Vector3d& x) const {
    const Offsets o = offsets(x);
    if (std::max(o.radial, o.beyond) <= 0) return Eigen::Vector3d::Zero();
    if (o.radial >= o.beyond) return o.off / o.off.norm();
    return (o.t < 0 ? -1.0 : 1.0) * along / len;
  }

 private:
  // x's place along the axis (t, 0..1 on it), its offset from the nearest axis point, and how far
  // it lies beyond the side surface (radial) and past the nearer end's plane (beyond).
  struct Offsets {
    double t;
    Eigen::Vector3d off;
    double radial, beyond;
  };
  Offsets offsets(const Eigen::Vector3d& x) const {
    Offsets o;
    o.t = len2 > 0 ? (x - start).dot(along) / len2 : 0.0;
    o.off = x - (start + std::clamp(o.t, 0.0, 1.0) * along);
    o.radial = o.off.norm() - radius;
    o.beyond = o.t < 0 ? -o.t * len : (o.t > 1 ? (o.t - 1) * len : 0.0);
    return o;
  }
};

// A limb chain, proximal to distal: shoulder-elbow-wrist or hip-knee-ankle and its two parts.
struct LimbChain {
  Joint a, b, c;
  BodyPart upper, lower;
};
// Left arm, right arm, left leg, right leg.
extern const LimbChain kLimbChains[4];

// A point sampled on the model, with the part it belongs to.
struct ModelPoint {
  Eigen::Vector3d position;
  BodyPart part;
};

class BodyModel {
 public:
  // Cylinders with typical adult radii and the bone lengths of `skeleton` (which must be complete).
  static BodyModel fromSkeleton(const Skeleton& skeleton);

  // Cylinder lengths from the bone lengths of `skeleton` (radii kept).
  void updateLengths(const Skeleton& skeleton);
  // The same model with each left part's dimensions on the right one and back: with a mirrored
  // pose (skeleton.h), the same body facing the other way.
  BodyModel mirrored() const;

  const Cylinder& cylinder(BodyPart p) const { return cylinders_[idx(p) - 1]; }
  Cylinder& cylinder(BodyPart p) { return cylinders_[idx(p) - 1]; }
  const std::array<Cylinder, kNumParts>& cylinders() const { return cylinders_; }

  // End points of a cylinder's axis for the joint positions of `pose`.
  void axis(BodyPart p, const Skeleton& pose, Eigen::Vector3d& start, Eigen::Vector3d& end) const;
  PartSolid solid(BodyPart p, const Skeleton& pose) const;
  // Every part's, indexed by part id - 1.
  std::array<PartSolid, kNumParts> solids(const Skeleton& pose) const;
  // Distance from x to the cylinder's solid (0 inside).
  double distanceToPart(BodyPart p, const Skeleton& pose, const Eigen::Vector3d& x) const {
    return solid(p, pose).distance(x);
  }
  // Points on the side surfaces of every cylinder, about `spacing` metres apart.
  std::vector<ModelPoint> sampleSurface(const Skeleton& pose, double spacing) const;

 private:
  std::array<Cylinder, kNumParts> cylinders_;
};

}  // namespace voxcap

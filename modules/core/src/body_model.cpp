#include "voxcap/core/body_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>

namespace voxcap {
namespace {

const char* const kPartNames[kNumParts + 1] = {
    "none",        "head",        "torso",       "l_upper_arm", "r_upper_arm", "l_lower_arm",
    "r_lower_arm", "l_upper_leg", "r_upper_leg", "l_lower_leg", "r_lower_leg"};

struct PartSpec {
  BodyPart part;
  Joint proximal, distal;
  double radius, distal_extension, proximal_inset;
};

// Typical adult radii (metres); the init stage replaces them with the subject's own.
const PartSpec kSpecs[kNumParts] = {
    {BodyPart::Head, Joint::Neck, Joint::Head, 0.095, 0.10, 0.05},
    {BodyPart::Torso, Joint::Neck, Joint::Pelvis, 0.15, 0.0, 0.0},
    {BodyPart::LUpperArm, Joint::LShoulder, Joint::LElbow, 0.05, 0.0, 0.0},
    {BodyPart::RUpperArm, Joint::RShoulder, Joint::RElbow, 0.05, 0.0, 0.0},
    {BodyPart::LLowerArm, Joint::LElbow, Joint::LWrist, 0.04, 0.08, 0.0},
    {BodyPart::RLowerArm, Joint::RElbow, Joint::RWrist, 0.04, 0.08, 0.0},
    {BodyPart::LUpperLeg, Joint::LHip, Joint::LKnee, 0.075, 0.0, 0.0},
    {BodyPart::RUpperLeg, Joint::RHip, Joint::RKnee, 0.075, 0.0, 0.0},
    {BodyPart::LLowerLeg, Joint::LKnee, Joint::LAnkle, 0.055, 0.05, 0.0},
    {BodyPart::RLowerLeg, Joint::RKnee, Joint::RAnkle, 0.055, 0.05, 0.0},
};

}  // namespace

const char* partName(BodyPart p) { return kPartNames[idx(p)]; }

const LimbChain kLimbChains[4] = {
    {Joint::LShoulder, Joint::LElbow, Joint::LWrist, BodyPart::LUpperArm, BodyPart::LLowerArm},
    {Joint::RShoulder, Joint::RElbow, Joint::RWrist, BodyPart::RUpperArm, BodyPart::RLowerArm},
    {Joint::LHip, Joint::LKnee, Joint::LAnkle, BodyPart::LUpperLeg, BodyPart::LLowerLeg},
    {Joint::RHip, Joint::RKnee, Joint::RAnkle, BodyPart::RUpperLeg, BodyPart::RLowerLeg},
};

BodyModel BodyModel::fromSkeleton(const Skeleton& skeleton) {
  BodyModel model;
  for (int i = 0; i < kNumParts; ++i) {
    const PartSpec& s = kSpecs[i];
    Cylinder& c = model.cylinders_[i];
    c.part = s.part;
    c.proximal = s.proximal;
    c.distal = s.distal;
    c.radius = s.radius;
    c.distal_extension = s.distal_extension;
    c.proximal_inset = s.proximal_inset;
    c.length = (skeleton[s.distal] - skeleton[s.proximal]).norm();
  }
  return model;
}

BodyModel BodyModel::mirrored() const {
  BodyModel out = *this;
  for (const auto& [l, r] : {std::make_pair(BodyPart::LUpperArm, BodyPart::RUpperArm),
                             std::make_pair(BodyPart::LLowerArm, BodyPart::RLowerArm),
                             std::make_pair(BodyPart::LUpperLeg, BodyPart::RUpperLeg),
                             std::make_pair(BodyPart::LLowerLeg, BodyPart::RLowerLeg)})
    for (const auto& [to, from] : {std::make_pair(l, r), std::make_pair(r, l)}) {
      Cylinder& c = out.cylinder(to);
      const Cylinder& source = cylinder(from);
      c.radius = source.radius;
      c.length = source.length;
      c.distal_extension = source.distal_extension;
      c.proximal_inset = source.proximal_inset;
    }
  return out;
}

void BodyModel::updateLengths(const Skeleton& skeleton) {
  for (Cylinder& c : cylinders_) c.length = (skeleton[c.distal] - skeleton[c.proximal]).norm();
}

void BodyModel::axis(BodyPart p, const Skeleton& pose, Eigen::Vector3d& start,
                     Eigen::Vector3d& end) const {
  const Cylinder& c = cylinder(p);
  const Eigen::Vector3d a = pose[c.proximal];
  const Eigen::Vector3d b = pose[c.distal];
  Eigen::Vector3d u = b - a;
  const double n = u.norm();
  u = n > 1e-12 ? Eigen::Vector3d(u / n) : Eigen::Vector3d::UnitZ();
  start = a + c.proximal_inset * u;
  end = b + c.distal_extension * u;
}

PartSolid BodyModel::solid(BodyPart p, const Skeleton& pose) const {
  PartSolid out;
  Eigen::Vector3d end;
  axis(p, pose, out.start, end);
  out.along = end - out.start;
  out.len2 = out.along.squaredNorm();
  out.len = std::sqrt(out.len2);
  out.radius = cylinder(p).radius;
  return out;
}

std::array<PartSolid, kNumParts> BodyModel::solids(const Skeleton& pose) const {
  std::array<PartSolid, kNumParts> out;
  for (int q = 0; q < kNumParts; ++q) out[q] = solid(partAt(q), pose);
  return out;
}

std::vector<ModelPoint> BodyModel::sampleSurface(const Skeleton& pose, double spacing) const {
  std::vector<ModelPoint> points;
  for (const Cylinder& c : cylinders_) {
    Eigen::Vector3d s, e;
    axis(c.part, pose, s, e);
    const Eigen::Vector3d d = e - s;
    const double len = d.norm();
    const Eigen::Vector3d u = len > 1e-12 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitZ();
    // Any unit vector orthogonal to the axis, then the third of the frame.
    const Eigen::Vector3d v = u.unitOrthogonal();
    const Eigen::Vector3d w = u.cross(v);
    const int rings = std::max(2, static_cast<int>(std::ceil(len / spacing)) + 1);
    const int around = std::max(6, static_cast<int>(std::ceil(2 * M_PI * c.radius / spacing)));
    for (int i = 0; i < rings; ++i) {
      const Eigen::Vector3d centre = s + d * (static_cast<double>(i) / (rings - 1));
      for (int k = 0; k < around; ++k) {
        const double a = 2 * M_PI * k / around;
        points.push_back({centre + c.radius * (std::cos(a) * v + std::sin(a) * w), c.part});
      }
    }
  }
  return points;
}

}  // namespace voxcap

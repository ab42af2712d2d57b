#include "poses.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "voxcap/core/body_model.h"

namespace voxcap::test {
namespace {

// The subject's left (shoulder to shoulder, level) and forward.
Eigen::Vector3d levelLeft(const Skeleton& s) {
  Eigen::Vector3d left = s[Joint::LShoulder] - s[Joint::RShoulder];
  left.z() = 0;
  return left.normalized();
}
Eigen::Vector3d forwardOf(const Skeleton& s) {
  return levelLeft(s).cross(Eigen::Vector3d::UnitZ());
}

// The knee of a leg from hip to ankle, bent forwards, the bones' lengths kept.
Eigen::Vector3d kneeBetween(const Eigen::Vector3d& hip, const Eigen::Vector3d& ankle, double thigh,
                            double shin, const Eigen::Vector3d& forward) {
  const Eigen::Vector3d along = ankle - hip;
  const double c = along.norm();
  const double x = (thigh * thigh - shin * shin + c * c) / (2 * c);
  const Eigen::Vector3d axis = along / c;
  Eigen::Vector3d out = forward - forward.dot(axis) * axis;
  return hip + x * axis + std::sqrt(std::max(0.0, thigh * thigh - x * x)) * out.normalized();
}

}  // namespace

Skeleton armsAtSides(Skeleton s, double degrees) {
  const Eigen::Vector3d left = levelLeft(s);
  const double a = degrees * M_PI / 180;
  for (int side = 0; side < 2; ++side) {
    const Joint sh = side ? Joint::RShoulder : Joint::LShoulder;
    const Joint el = side ? Joint::RElbow : Joint::LElbow;
    const Joint wr = side ? Joint::RWrist : Joint::LWrist;
    const Eigen::Vector3d out = side ? Eigen::Vector3d(-left) : left;
    const Eigen::Vector3d dir = -std::cos(a) * Eigen::Vector3d::UnitZ() + std::sin(a) * out;
    const double upper = s.boneLength(el), fore = s.boneLength(wr);
    s.set(el, s[sh] + upper * dir);
    s.set(wr, s[el] + fore * dir);
  }
  return s;
}

Skeleton feetTogether(Skeleton s, double apart) {
  const Eigen::Vector3d left = levelLeft(s), mid = 0.5 * (s[Joint::LAnkle] + s[Joint::RAnkle]);
  for (int side = 0; side < 2; ++side) {
    const Joint hip = side ? Joint::RHip : Joint::LHip, knee = side ? Joint::RKnee : Joint::LKnee,
                ankle = side ? Joint::RAnkle : Joint::LAnkle;
    const double thigh = s.boneLength(knee), shin = s.boneLength(ankle);
    const Eigen::Vector3d a = mid + (side ? -0.5 : 0.5) * apart * left;
    s.set(ankle, Eigen::Vector3d(a.x(), a.y(), s[ankle].z()));
    s.set(knee, kneeBetween(s[hip], s[ankle], thigh, shin, forwardOf(s)));
  }
  return s;
}

Skeleton squat(Skeleton s, double drop) {
  const Eigen::Vector3d forward = forwardOf(s);
  const double thigh[2] = {s.boneLength(Joint::LKnee), s.boneLength(Joint::RKnee)};
  const double shin[2] = {s.boneLength(Joint::LAnkle), s.boneLength(Joint::RAnkle)};
  for (Joint j :
       {Joint::Head, Joint::Neck, Joint::Pelvis, Joint::LShoulder, Joint::RShoulder, Joint::LElbow,
        Joint::RElbow, Joint::LWrist, Joint::RWrist, Joint::LHip, Joint::RHip})
    s.set(j, s[j] - drop * Eigen::Vector3d::UnitZ() + 0.3 * drop * forward);
  for (int side = 0; side < 2; ++side) {
    const Joint hip = side ? Joint::RHip : Joint::LHip, knee = side ? Joint::RKnee : Joint::LKnee,
                ankle = side ? Joint::RAnkle : Joint::LAnkle;
    s.set(knee, kneeBetween(s[hip], s[ankle], thigh[side], shin[side], forward));
  }
  // The arms reach forwards for balance, 20 degrees below level.
  const Eigen::Vector3d reach =
      std::cos(0.35) * forward - std::sin(0.35) * Eigen::Vector3d::UnitZ();
  for (const auto& [sh, el, wr] :
       {std::make_tuple(Joint::LShoulder, Joint::LElbow, Joint::LWrist),
        std::make_tuple(Joint::RShoulder, Joint::RElbow, Joint::RWrist)}) {
    const double upper = s.boneLength(el), fore = s.boneLength(wr);
    s.set(el, s[sh] + upper * reach);
    s.set(wr, s[el] + fore * reach);
  }
  return s;
}

Skeleton turnedAbout(const Skeleton& s, const Eigen::Vector3d& axis, double degrees) {
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(degrees * M_PI / 180.0, axis).toRotationMatrix();
  Skeleton out = s;
  for (int j = 0; j < kNumJoints; ++j)
    out.position[j] = s[Joint::Pelvis] + turn * (s.position[j] - s[Joint::Pelvis]);
  return out;
}

Skeleton mostBentKnee(const std::vector<Skeleton>& frames, double* degrees) {
  Skeleton best;
  double most = -1;
  for (const Skeleton& s : frames)
    for (const LimbChain& leg : {kLimbChains[2], kLimbChains[3]}) {
      const double cosine =
          (s[leg.b] - s[leg.a]).normalized().dot((s[leg.c] - s[leg.b]).normalized());
      const double bend = std::acos(std::clamp(cosine, -1.0, 1.0)) * 180 / M_PI;
      if (bend > most) most = bend, best = s;
    }
  if (degrees) *degrees = most;
  return best;
}

}  // namespace voxcap::test

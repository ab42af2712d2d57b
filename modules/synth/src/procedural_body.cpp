#include "voxcap/synth/procedural_body.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "voxcap/core/error.h"

namespace voxcap {

bool Ellipsoid::contains(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d q = (axes.transpose() * (x - centre)).cwiseQuotient(radii);
  return q.squaredNorm() <= 1.0;
}

BodyBuild parseBodyBuild(const std::string& text) {
  BodyBuild b;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq);
    char* end = nullptr;
    const std::string value = eq == std::string::npos ? "" : item.substr(eq + 1);
    const double v = std::strtod(value.c_str(), &end);
    if (eq == std::string::npos || end != value.c_str() + value.size() || value.empty())
      throw Error("body option '" + item + "' must be key=number (keys: height, build)");
    if (key == "height") {
      if (v < 1.2 || v > 2.2) throw Error("body height must be 1.2 .. 2.2 m");
      b.height = v;
    } else if (key == "build") {
      if (v < 0.6 || v > 1.6) throw Error("body build must be 0.6 .. 1.6");
      b.girth = v;
    } else {
      throw Error("unknown body option '" + key + "' (valid: height, build)");
    }
  }
  return b;
}

namespace {

// Frame whose first column is `axis`, second as close to `hint` as possible.
Eigen::Matrix3d frameAlong(const Eigen::Vector3d& axis, const Eigen::Vector3d& hint) {
  const Eigen::Vector3d a = axis.normalized();
  Eigen::Vector3d b = hint - hint.dot(a) * a;
  if (b.norm() < 1e-6) b = a.unitOrthogonal();
  b.normalize();
  Eigen::Matrix3d m;
  m.col(0) = a;
  m.col(1) = b;
  m.col(2) = a.cross(b);
  return m;
}

// A tapered limb from a to b: overlapping spheres whose radius goes from ra to rb.
void taper(std::vector<Ellipsoid>& out, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
           double ra, double rb, BodyPart part) {
  const double len = (b - a).norm();
  const int n = std::max(2, static_cast<int>(std::ceil(len / (0.45 * std::min(ra, rb)))) + 1);
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1);
    const double r = (1 - t) * ra + t * rb;
    out.push_back(
        {a + t * (b - a), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(r), part});
  }
}

}  // namespace

std::vector<Ellipsoid> proceduralBody(const Skeleton& s, const BodyBuild& build) {
  const double k = build.height / 1.75;  // length scale of radii
  const double g = k * build.girth;      // girth scale
  std::vector<Ellipsoid> body;
  const Eigen::Vector3d pelvis = s[Joint::Pelvis], neck = s[Joint::Neck];
  Eigen::Vector3d up = neck - pelvis;
  const double spine = up.norm();
  up.normalize();
  const Eigen::Vector3d left = torsoLeft(s), forward = torsoForward(s);

  // Head: an ellipsoid around the head centre, slightly forward; neck between.
  const Eigen::Vector3d head_up = (s[Joint::Head] - neck).normalized();
  Eigen::Matrix3d head_axes = frameAlong(head_up, forward);
  body.push_back({s[Joint::Head] + 0.012 * k * head_up + 0.01 * k * forward, head_axes,
                  Eigen::Vector3d(0.115 * k, 0.10 * k, 0.08 * k), BodyPart::Head});
  taper(body, neck, neck + 0.6 * (s[Joint::Head] - neck), 0.055 * g, 0.05 * g, BodyPart::Head);

  // Torso: elliptical slices from the hips to the shoulders, widest at chest and hips, narrow
  // waist.
  const Eigen::Matrix3d torso_axes = frameAlong(up, left);
  const int slices = 9;
  for (int i = 0; i < slices; ++i) {
    const double t = static_cast<double>(i) / (slices - 1);
    const double width = (0.16 - 0.04 * std::sin(M_PI * std::min(1.0, t / 0.75)) + 0.025 * t) *
                         g;                                         // half, left-right
    const double depth = (0.105 + 0.015 * std::sin(M_PI * t)) * g;  // half, front-back
    body.push_back({pelvis + (0.02 + 0.9 * t) * spine * up, torso_axes,
                    Eigen::Vector3d(0.45 * spine / (slices - 1) * 2.2, width, depth),
                    BodyPart::Torso});
  }
  // Shoulders and hip joints filled out.
  for (Joint j : {Joint::LShoulder, Joint::RShoulder})
    body.push_back({s[j] - 0.01 * k * up, Eigen::Matrix3d::Identity(),
                    Eigen::Vector3d::Constant(0.058 * g), BodyPart::Torso});
  // The pelvis filled out above the hip joints (below them is the thigh).
  for (Joint j : {Joint::LHip, Joint::RHip})
    body.push_back({s[j] + 0.04 * k * up, Eigen::Matrix3d::Identity(),
                    Eigen::Vector3d::Constant(0.075 * g), BodyPart::Torso});

  // Limbs, hands and feet.
  struct Limb {
    Joint a, b, c;
    BodyPart upper, lower;
    double r0, r1, r2;
  };
  const Limb limbs[4] = {
      {Joint::LShoulder, Joint::LElbow, Joint::LWrist, BodyPart::LUpperArm, BodyPart::LLowerArm,
       0.050, 0.038, 0.030},
      {Joint::RShoulder, Joint::RElbow, Joint::RWrist, BodyPart::RUpperArm, BodyPart::RLowerArm,
       0.050, 0.038, 0.030},
      {Joint::LHip, Joint::LKnee, Joint::LAnkle, BodyPart::LUpperLeg, BodyPart::LLowerLeg, 0.080,
       0.052, 0.038},
      {Joint::RHip, Joint::RKnee, Joint::RAnkle, BodyPart::RUpperLeg, BodyPart::RLowerLeg, 0.080,
       0.052, 0.038},
  };
  for (int i = 0; i < 4; ++i) {
    const Limb& L = limbs[i];
    taper(body, s[L.a], s[L.b], L.r0 * g, L.r1 * g, L.upper);
    taper(body, s[L.b], s[L.c], L.r1 * g, L.r2 * g, L.lower);
    if (i < 2) {  // hand: a flat ellipsoid past the wrist, along the forearm
      const Eigen::Vector3d d = (s[L.c] - s[L.b]).normalized();
      body.push_back({s[L.c] + 0.085 * k * d, frameAlong(d, forward),
                      Eigen::Vector3d(0.085 * k, 0.045 * k, 0.022 * k), L.lower});
    } else {  // foot: below the ankle, pointing forwards
      const Eigen::Vector3d shin = (s[L.b] - s[L.c]).normalized();
      Eigen::Vector3d fwd = forward - forward.dot(shin) * shin;
      fwd.normalize();
      body.push_back({s[L.c] + 0.065 * k * fwd - 0.035 * k * shin, frameAlong(fwd, left),
                      Eigen::Vector3d(0.125 * k, 0.045 * k, 0.042 * k), L.lower});
    }
  }
  return body;
}

}  // namespace voxcap

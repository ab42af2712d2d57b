#include <catch2/catch.hpp>
#include <set>

#include "voxcap/core/body_model.h"

using namespace voxcap;

namespace {
Skeleton standing() {
  Skeleton s;
  s.set(Joint::Pelvis, {0, 0, 0.95});
  s.set(Joint::Neck, {0, 0, 1.45});
  s.set(Joint::Head, {0, 0, 1.62});
  for (int side : {-1, 1}) {
    const bool left = side > 0;  // subject faces -Y, so the subject's left is +X
    s.set(left ? Joint::LShoulder : Joint::RShoulder, {side * 0.18, 0, 1.42});
    s.set(left ? Joint::LElbow : Joint::RElbow, {side * 0.20, 0, 1.12});
    s.set(left ? Joint::LWrist : Joint::RWrist, {side * 0.21, 0, 0.86});
    s.set(left ? Joint::LHip : Joint::RHip, {side * 0.09, 0, 0.93});
    s.set(left ? Joint::LKnee : Joint::RKnee, {side * 0.10, 0, 0.50});
    s.set(left ? Joint::LAnkle : Joint::RAnkle, {side * 0.10, 0, 0.08});
  }
  return s;
}
}  // namespace

TEST_CASE("the model has the paper's 10 cylinders with lengths from the skeleton", "[body_model]") {
  const Skeleton s = standing();
  const BodyModel m = BodyModel::fromSkeleton(s);
  std::set<int> parts;
  for (const Cylinder& c : m.cylinders()) {
    parts.insert(idx(c.part));
    CHECK(c.radius > 0);
    CHECK(c.length == Approx((s[c.distal] - s[c.proximal]).norm()));
  }
  CHECK(parts.size() == 10);
  CHECK(m.cylinder(BodyPart::LLowerLeg).length == Approx(0.42));
}

TEST_CASE("surface samples lie on their own cylinder's surface", "[body_model]") {
  const Skeleton s = standing();
  const BodyModel m = BodyModel::fromSkeleton(s);
  const auto pts = m.sampleSurface(s, 0.02);
  REQUIRE(pts.size() > 500);
  std::set<int> seen;
  for (const ModelPoint& p : pts) {
    seen.insert(idx(p.part));
    CHECK(m.distanceToPart(p.part, s, p.position) < 1e-9);
    // Just outside along the radial direction it is no longer inside.
    Eigen::Vector3d a, b;
    m.axis(p.part, s, a, b);
    const Eigen::Vector3d u = (b - a).normalized();
    Eigen::Vector3d radial = (p.position - a) - (p.position - a).dot(u) * u;
    CHECK(radial.norm() == Approx(m.cylinder(p.part).radius).margin(1e-9));
  }
  CHECK(seen.size() == 10);
}

TEST_CASE("distance to a part is zero inside and grows outside", "[body_model]") {
  const Skeleton s = standing();
  const BodyModel m = BodyModel::fromSkeleton(s);
  CHECK(m.distanceToPart(BodyPart::Torso, s, {0, 0, 1.2}) == 0.0);
  CHECK(m.distanceToPart(BodyPart::Torso, s, {0.5, 0, 1.2}) == Approx(0.5 - 0.15));
  CHECK(m.distanceToPart(BodyPart::Head, s, {0, 0, 1.62 + 0.10 + 0.2}) == Approx(0.2));
}

TEST_CASE("a part's distance gradient matches central differences outside it, and is zero inside",
          "[body_model]") {
  PartSolid s;
  s.start = Eigen::Vector3d(0.1, -0.2, 0.3);
  s.along = Eigen::Vector3d(0.05, 0.1, 0.4);
  s.len2 = s.along.squaredNorm();
  s.len = std::sqrt(s.len2);
  s.radius = 0.06;
  int outside = 0;
  for (int i = 0; i < 400; ++i) {
    // Points around the capsule: beside it, past either end, and inside.
    const double t = -0.4 + 1.8 * ((i * 37) % 100) / 100.0, a = 0.1 * i,
                 r = 0.02 + 0.002 * (i % 60);
    const Eigen::Vector3d u = s.along / s.len, v = u.unitOrthogonal(), w = u.cross(v);
    const Eigen::Vector3d x = s.start + t * s.along + r * (std::cos(a) * v + std::sin(a) * w);
    const Eigen::Vector3d g = s.gradient(x);
    if (s.distance(x) == 0) {
      CHECK(g.norm() == 0);
      continue;
    }
    Eigen::Vector3d central;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = 1e-7 * Eigen::Vector3d::Unit(k);
      central[k] = (s.distance(x + e) - s.distance(x - e)) / 2e-7;
    }
    if (std::abs(central.norm() - 1) > 1e-3)
      continue;  // on a kink (an end's rim): either side's gradient
    ++outside;
    CAPTURE(t, r, g.transpose(), central.transpose());
    CHECK((g - central).norm() < 1e-5);
  }
  CHECK(outside > 100);
}

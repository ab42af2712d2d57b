#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "carved_body.h"
#include "scene.h"
#include "voxcap/detection/extremities.h"
#include "voxcap/init/initializer.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/synth/rig_presets.h"

using namespace voxcap;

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

// Both arms hanging straight down from the shoulders, `degrees` out to the side.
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

// Feet `apart` metres (ankle to ankle) under the hips, the knees straightened to reach them.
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

// A squat: the body lowered by `drop` metres over feet that stay, the knees bending forwards, the
// arms held out in front. (Hands hanging against the knees join them in the hull: no detection
// from the volume alone can tell them apart there.)
Skeleton crouch(Skeleton s, double drop) {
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

// The largest distance from a truth joint to the detected joint matched to it: the head to the
// head, each wrist and each ankle to the nearer of the two detected (left from right is not
// decided by detection; the pair is matched the better way round).
double worstMiss(const BodyDetection& d, const Skeleton& truth) {
  std::vector<Eigen::Vector3d> hands, feet;
  for (const Extremity& e : d.extremities)
    if (e.kind == ExtremityKind::Hand)
      hands.push_back(e.joint);
    else if (e.kind == ExtremityKind::Foot)
      feet.push_back(e.joint);
  REQUIRE(hands.size() == 2);
  REQUIRE(feet.size() == 2);
  auto pair = [](const std::vector<Eigen::Vector3d>& found, const Eigen::Vector3d& a,
                 const Eigen::Vector3d& b) {
    const double straight = std::max((found[0] - a).norm(), (found[1] - b).norm());
    const double crossed = std::max((found[0] - b).norm(), (found[1] - a).norm());
    return std::min(straight, crossed);
  };
  const Extremity* head = d.first(ExtremityKind::Head);
  REQUIRE(head);
  return std::max({(head->joint - truth[Joint::Head]).norm(),
                   pair(hands, truth[Joint::LWrist], truth[Joint::RWrist]),
                   pair(feet, truth[Joint::LAnkle], truth[Joint::RAnkle])});
}

}  // namespace

TEST_CASE("the extremities of a carved body are found in poses the paper's start refuses",
          "[detection]") {
  const Rig rig = rigPreset("he4");
  const test::CarvedBody carver(rig);
  const Skeleton standing = builtinMotion("combo", 120, 60).frames[0];
  const Motion jog = builtinMotion("jog", 120, 60);
  struct Case {
    const char* name;
    Skeleton pose;
  };
  const std::vector<Case> cases = {
      {"arms at the sides", armsAtSides(standing, 12)},
      {"feet together", feetTogether(standing, 0.14)},
      {"arms at the sides, feet together", feetTogether(armsAtSides(standing, 12), 0.14)},
      {"a crouch", crouch(standing, 0.25)},
      {"a run, mid-stride", jog.frames[20]},
      {"a run, legs crossing", jog.frames[35]},
  };
  test::TempDir dir;
  InitOptions init_options;
  init_options.grid = carver.grid();
  const Initializer paper(rig, init_options, dir.path());
  int refused = 0;
  for (const Case& c : cases) {
    SilhouetteSet sil;
    sil.masks = carver.silhouettes(c.pose);
    const InitResult start = paper.run(sil);
    refused += !start.ok;
    const LabelledCloud cloud = carver.carve(c.pose);
    const BodyDetection d = detectExtremities(cloud, carver.grid());
    CAPTURE(c.name, d.reason);
    REQUIRE(d.ok);
    const double miss = worstMiss(d, c.pose);
    CAPTURE(miss);
    CHECK(miss < 0.08);
    // The torso's axis points from the core towards the head.
    CHECK(d.up.dot((c.pose[Joint::Neck] - c.pose[Joint::Pelvis]).normalized()) > std::cos(0.5));
  }
  // Most of these the paper's Sec. 3 start refuses (arms at the sides of 12 degrees and the run's
  // crossing legs it takes).
  CHECK(refused >= 4);
}

TEST_CASE("too small a volume is no body", "[detection]") {
  LabelledCloud blob;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k)
        blob.push_back(VoxelPoint(0.02f * i + 0.01f, 0.02f * j + 0.01f, 0.02f * k + 0.01f));
  const BodyDetection d = detectExtremities(blob, test::gridOf(blob));
  CHECK_FALSE(d.ok);
  CHECK_THAT(d.reason, Catch::Contains("125 voxels"));
}

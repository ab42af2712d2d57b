#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "scene.h"
#include "voxcap/core/error.h"
#include "voxcap/motion/bvh.h"
#include "voxcap/motion/motion.h"

using namespace voxcap;

namespace {

const char* kChain = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT Knee
  {
    OFFSET 0 -10 0
    CHANNELS 3 Xrotation Zrotation Yrotation
    End Site
    {
      OFFSET 0 -10 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.5
1 2 3 0 0 0 0 0 0
0 0 0 90 0 0 90 0 0
)";

std::string errorOf(const std::string& text) {
  try {
    parseBvh(text, "x.bvh");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string shared(const std::string& rel) {
  const std::string dir = test::sharedDir();
  return dir.empty() ? "" : dir + "/data/mocap/" + rel;
}

}  // namespace

TEST_CASE("BVH forward kinematics composes channels in the listed order", "[bvh]") {
  const BvhClip clip = parseBvh(kChain, "chain.bvh");
  REQUIRE(clip.joints.size() == 2);
  CHECK(clip.channel_count == 9);
  CHECK(clip.fps() == Approx(2.0));
  std::vector<Eigen::Vector3d> p, e;
  clip.positions(0, p, e);
  CHECK((p[0] - Eigen::Vector3d(1, 2, 3)).norm() < 1e-12);
  CHECK((p[1] - Eigen::Vector3d(1, -8, 3)).norm() < 1e-12);
  CHECK((e[1] - Eigen::Vector3d(1, -18, 3)).norm() < 1e-12);
  // Frame 1: root Z +90 turns the leg (pointing -Y) to +X; the knee's X +90 (listed first) then
  // turns its own -Y child towards -Z in the knee frame, which the root turned: it stays along -Z.
  clip.positions(1, p, e);
  CHECK((p[1] - Eigen::Vector3d(10, 0, 0)).norm() < 1e-9);
  CHECK((e[1] - Eigen::Vector3d(10, 0, -10)).norm() < 1e-9);
}

TEST_CASE("malformed BVH files are reported with the line", "[bvh]") {
  CHECK_THAT(errorOf("HIERARCHY\nROOT a\n{\n OFFSET 0 0 x\n}\n"),
             Catch::Contains("x.bvh:4") && Catch::Contains("'x' is not a number"));
  CHECK_THAT(errorOf("HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 Wrotation\n}\n"),
             Catch::Contains("unknown channel 'Wrotation'"));
  CHECK_THAT(errorOf("HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 "
                     "Xrotation\n}\nMOTION\nFrames: 3\nFrame Time: 0.1\n1\n2\n"),
             Catch::Contains("file ends after 2 of 3 frames"));
  CHECK_THAT(errorOf("HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 "
                     "Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2\n"),
             Catch::Contains("extra values"));
  CHECK_THAT(errorOf("MOTION\n"),
             Catch::Contains("x.bvh:1") && Catch::Contains("expected 'HIERARCHY'"));
  CHECK_THROWS_WITH(readBvh("/nonexistent.bvh"),
                    Catch::Contains("/nonexistent.bvh: cannot be opened"));
}

TEST_CASE("the shared CMU clips load with their frame counts, rates and naming schemes",
          "[bvh][shared]") {
  if (test::sharedDir().empty()) {
    WARN("skipped: ../shared/data is absent");
    return;
  }
  struct Case {
    const char* file;
    int frames;
    double fps;
    const char* scheme;
  };
  for (const Case& c : {Case{"cmu_mbfriendly/12_03.bvh", 566, 120, "motionbuilder"},
                        Case{"cmu_mbfriendly/131_01.bvh", 994, 120, "3dsmax"},
                        Case{"cmu_dazfriendly/02_01.bvh", 344, 120, "daz"},
                        Case{"cmu_dazfriendly/09_01.bvh", 149, 120, "daz"},
                        Case{"cmu_asfnames/16_01.bvh", 322, 30, "asf"}}) {
    INFO(c.file);
    const BvhClip clip = readBvh(shared(c.file));
    CHECK(clip.frameCount() == c.frames);
    CHECK(clip.fps() == Approx(c.fps).epsilon(0.001));
    CHECK(bvhNamingScheme(clip) == c.scheme);
  }
}

TEST_CASE("CMU clips become plausible metric Z-up motions", "[bvh][shared]") {
  if (test::sharedDir().empty()) {
    WARN("skipped: ../shared/data is absent");
    return;
  }
  for (const char* file :
       {"cmu_mbfriendly/12_03.bvh", "cmu_mbfriendly/131_01.bvh", "cmu_dazfriendly/02_01.bvh",
        "cmu_dazfriendly/07_01.bvh", "cmu_asfnames/16_01.bvh"}) {
    INFO(file);
    const BvhClip clip = readBvh(shared(file));
    BvhImportOptions opt;
    opt.fps = clip.fps();
    const Motion m = motionFromBvh(clip, opt);
    REQUIRE(m.frameCount() > 100);
    // Standing height and bone lengths constant over the clip.
    const Skeleton& s0 = m.frames[0];
    CHECK(s0[Joint::Head].z() - std::min(s0[Joint::LAnkle].z(), s0[Joint::RAnkle].z()) > 1.2);
    CHECK(s0[Joint::Head].z() - std::min(s0[Joint::LAnkle].z(), s0[Joint::RAnkle].z()) < 1.9);
    for (Joint j : {Joint::LKnee, Joint::RAnkle, Joint::LElbow, Joint::RWrist}) {
      double lo = 1e9, hi = 0;
      for (const Skeleton& s : m.frames)
        lo = std::min(lo, s.boneLength(j)), hi = std::max(hi, s.boneLength(j));
      CHECK(hi - lo < 0.001);
      CHECK(lo > 0.15);
    }
    // Head above neck above pelvis above knees above ankles when standing or walking.
    CHECK(s0[Joint::Head].z() > s0[Joint::Neck].z());
    CHECK(s0[Joint::Neck].z() > s0[Joint::Pelvis].z());
    CHECK(s0[Joint::Pelvis].z() > s0[Joint::LKnee].z());
    CHECK(s0[Joint::LKnee].z() > s0[Joint::LAnkle].z());
  }
}

TEST_CASE("12_03: the T-pose frame is skipped and the walk travels about 3.9 m", "[bvh][shared]") {
  if (test::sharedDir().empty()) {
    WARN("skipped: ../shared/data is absent");
    return;
  }
  const BvhClip clip = readBvh(shared("cmu_mbfriendly/12_03.bvh"));
  CHECK(isTPose(bvhFrameJoints(clip, 0)));
  CHECK_FALSE(isTPose(bvhFrameJoints(clip, 1)));
  CHECK(guessMetresPerUnit(clip) == Approx(0.0564444));
  BvhImportOptions opt;
  opt.fps = 120;
  const Motion m = motionFromBvh(clip, opt);
  CHECK(m.frameCount() == 565);
  const double travel =
      (m.frames.back()[Joint::Pelvis] - m.frames.front()[Joint::Pelvis]).head<2>().norm();
  CHECK(travel == Approx(3.9).margin(0.25));
  // Walking forwards, the subject's left hip is on the left of the direction of travel.
  int left = 0, frames = 0;
  for (int f = 10; f + 10 < m.frameCount(); f += 5) {
    const Eigen::Vector3d v = m.frames[f + 10][Joint::Pelvis] - m.frames[f - 10][Joint::Pelvis];
    if (v.head<2>().norm() < 0.1) continue;
    const Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(v);
    ++frames;
    left += (m.frames[f][Joint::LHip] - m.frames[f][Joint::RHip]).dot(side) > 0;
  }
  CHECK(frames > 50);
  CHECK(left == frames);
  // Resampled to 60 Hz: half the frames, same path.
  opt.fps = 60;
  const Motion half = motionFromBvh(clip, opt);
  CHECK(std::abs(half.frameCount() - 283) <= 1);
  CHECK((half.frames.back()[Joint::Pelvis] - m.frames[2 * (half.frameCount() - 1)][Joint::Pelvis])
            .norm() < 1e-4);  // the file says .0083333 s, not 1/120
}

TEST_CASE("daz clips are in centimetres and skip their T-pose", "[bvh][shared]") {
  if (test::sharedDir().empty()) {
    WARN("skipped: ../shared/data is absent");
    return;
  }
  const BvhClip clip = readBvh(shared("cmu_dazfriendly/02_03.bvh"));
  CHECK(guessMetresPerUnit(clip) == 0.01);
  CHECK(isTPose(bvhFrameJoints(clip, 0)));
  // The T-pose, and the few frames the export spends blending out of it, are not motion.
  const int rest = leadingRestFrames(clip);
  CHECK(rest >= 1);
  CHECK(rest <= 5);
  BvhImportOptions opt;
  opt.fps = 120;
  const Motion m = motionFromBvh(clip, opt);
  CHECK(m.frameCount() == 174 - rest);
  auto step = [&](int f) {
    double s = 0;
    for (int j = 0; j < kNumJoints; ++j)
      s = std::max(s, (m.frames[f + 1].position[j] - m.frames[f].position[j]).norm());
    return s;
  };
  CHECK(step(0) < 2 * step(20));  // the first kept frame moves like the rest of the run
  CHECK(leadingRestFrames(readBvh(shared("cmu_asfnames/16_01.bvh"))) == 0);
  const BvhClip asf = readBvh(shared("cmu_asfnames/16_01.bvh"));
  opt.fps = 30;
  CHECK(motionFromBvh(asf, opt).frameCount() == 322);  // no T-pose frame in this one
}

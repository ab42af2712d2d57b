#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "builtin_stages.h"
#include "scene.h"
#include "voxcap/joint_map/joint_offsets.h"
#include "voxcap/motion/procedural_motion.h"

using namespace voxcap;

namespace {

// Offsets of the size the tracker's joints are off by (torso lengths), different on every joint
// and axis so that a mixed-up joint or axis shows.
JointOffsets someOffsets() {
  JointOffsets o;
  for (int k = 0; k < kNumJoints; ++k)
    o.offset[k] = Eigen::Vector3d(0.01 * (k + 1), -0.005 * k, 0.02 - 0.003 * k);
  return o;
}

// Poses of two built-in motions (a walk and arm gestures), each with the true pose the offsets
// give.
std::vector<PosePair> pairsFrom(const JointOffsets& offsets) {
  std::vector<PosePair> pairs;
  for (const char* name : {"walk", "gestures"}) {
    const Motion m = builtinMotion(name, 120, 60);
    for (const Skeleton& s : m.frames) pairs.push_back({s, applyJointOffsets(s, offsets)});
  }
  return pairs;
}

double maxDifference(const JointOffsets& a, const JointOffsets& b) {
  double d = 0;
  for (int k = 0; k < kNumJoints; ++k)
    d = std::max(d, (a.offset[k] - b.offset[k]).cwiseAbs().maxCoeff());
  return d;
}

}  // namespace

TEST_CASE("the learned offsets are the ones that made the true poses, lost frames or not",
          "[joint_map]") {
  const JointOffsets made = someOffsets();
  std::vector<PosePair> pairs = pairsFrom(made);
  CHECK(maxDifference(fitJointOffsets(pairs), made) < 1e-9);
  // A quarter of the frames lost: their estimates half a metre off in a random direction.
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (std::size_t i = 0; i < pairs.size(); i += 4)
    for (int k = 0; k < kNumJoints; ++k) {
      const Joint j = static_cast<Joint>(k);
      pairs[i].estimate.set(
          j, pairs[i].estimate[j] + 0.5 * Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized());
    }
  const JointOffsets robust = fitJointOffsets(pairs);
  CHECK(maxDifference(robust, made) < 0.01);
  // A mean would follow the lost frames: the check above can fail.
  JointOffsets mean;
  for (const PosePair& p : pairs) {
    Eigen::Matrix3d axes;
    const double s = (p.estimate[Joint::Neck] - p.estimate[Joint::Pelvis]).norm();
    REQUIRE(jointFrame(p.estimate, Joint::LWrist, axes));
    mean.offset[idx(Joint::LWrist)] +=
        axes * (p.truth[Joint::LWrist] - p.estimate[Joint::LWrist]) / s / pairs.size();
  }
  CHECK((mean.offset[idx(Joint::LWrist)] - made.offset[idx(Joint::LWrist)]).norm() > 0.02);
}

TEST_CASE("the offsets turn and move with the body", "[joint_map]") {
  const JointOffsets offsets = someOffsets();
  const Skeleton pose = builtinMotion("gestures", 40, 60).frames[33];
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.2, Eigen::Vector3d(0.1, 0.2, 1).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.4, -1.5, 0.2);
  Skeleton moved = pose;
  for (int k = 0; k < kNumJoints; ++k) moved.position[k] = R * pose.position[k] + t;
  const Skeleton a = applyJointOffsets(pose, offsets), b = applyJointOffsets(moved, offsets);
  for (int k = 0; k < kNumJoints; ++k) {
    CHECK((R * a.position[k] + t - b.position[k]).norm() < 1e-12);
    // Each joint moved by its offset's length in torso lengths.
    const double torso = (pose[Joint::Neck] - pose[Joint::Pelvis]).norm();
    CHECK((a.position[k] - pose.position[k]).norm() ==
          Approx(torso * offsets.offset[k].norm()).epsilon(1e-9));
  }
}

TEST_CASE("a joint without a frame stays; a joint no pair gives is named", "[joint_map]") {
  Skeleton pose = builtinMotion("walk", 10, 60).frames[5];
  pose.valid[idx(Joint::LElbow)] = false;
  const Skeleton out = applyJointOffsets(pose, someOffsets());
  CHECK(!out.has(Joint::LElbow));
  CHECK(out[Joint::LWrist] == pose[Joint::LWrist]);  // its frame runs along the missing forearm
  CHECK(out[Joint::RWrist] != pose[Joint::RWrist]);
  std::vector<PosePair> pairs = pairsFrom(someOffsets());
  for (PosePair& p : pairs) p.truth.valid[idx(Joint::RAnkle)] = false;
  CHECK_THROWS_WITH(fitJointOffsets(pairs), Catch::Contains("r_ankle"));
}

TEST_CASE(
    "pose.joint_offsets moves the joints and keeps the rest of the payload; a bad offset is "
    "named",
    "[joint_map]") {
  auto stage = builtinStages().create("pose.joint_offsets");
  stage->options().set("l_wrist", "-0.2 0.05 0");
  stage->initialize(StageContext{});
  PosePayload in;
  in.frame = 12;
  in.fitness = 0.8;
  in.reinitialised = true;
  in.pose = builtinMotion("walk", 20, 60).frames[12];
  // The stage reads nothing of the frame; a frame set needs a dataset all the same.
  test::TempDir dir;
  test::writeDataset(dir.file("ds"), test::ringRig(2), {});
  FrameContext frame(Dataset::open(dir.file("ds"))->frame(0));
  const PosePayload out = std::get<PosePayload>(stage->process(in, frame));
  CHECK(out.frame == 12);
  CHECK(out.fitness == 0.8);
  CHECK(out.reinitialised);
  JointOffsets expected;
  expected.offset[idx(Joint::LWrist)] = Eigen::Vector3d(-0.2, 0.05, 0);
  const Skeleton want = applyJointOffsets(in.pose, expected);
  for (int k = 0; k < kNumJoints; ++k)
    CHECK((out.pose.position[k] - want.position[k]).norm() < 1e-12);
  CHECK((out.pose[Joint::LWrist] - in.pose[Joint::LWrist]).norm() > 0.05);
  // An empty pose (a frame not tracked) passes as it is.
  PosePayload none;
  CHECK(std::get<PosePayload>(stage->process(none, frame)).pose.empty());
  // Off: the poses pass unchanged.
  stage->options().set("apply", "false");
  stage->initialize(StageContext{});
  CHECK(std::get<PosePayload>(stage->process(in, frame)).pose.position == in.pose.position);
  stage->options().set("l_wrist", "-0.2 0.05");
  CHECK_THROWS_WITH(stage->initialize(StageContext{}),
                    Catch::Contains("l_wrist") && Catch::Contains("three numbers"));
}

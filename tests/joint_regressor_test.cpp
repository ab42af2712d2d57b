#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <random>

#include "builtin_stages.h"
#include "scene.h"
#include "voxcap/joint_map/joint_regressor.h"
#include "voxcap/motion/procedural_motion.h"

using namespace voxcap;

namespace {

// A pose-dependent error of the kind the tracker makes: the left shoulder sits higher along the
// torso the more its upper arm points up the torso (by 0.05 torso lengths hanging), and the neck
// sits forward as the trunk bends forward (the world's up leans back in the torso's frame). Both
// linear in the pose's directions seen in the torso's frame (jointFrame), in torso lengths. Truth =
// estimate + this, so the regressor must learn it from the pose alone.
Skeleton truthFor(const Skeleton& estimate) {
  Eigen::Matrix3d axes;  // rows: along the torso, left, forward
  REQUIRE(jointFrame(estimate, Joint::Pelvis, axes));
  const double torso = (estimate[Joint::Neck] - estimate[Joint::Pelvis]).norm();
  const Eigen::Vector3d arm =
      axes * (estimate[Joint::LElbow] - estimate[Joint::LShoulder]).normalized();
  const Eigen::Vector3d up = axes * Eigen::Vector3d::UnitZ();
  Skeleton truth = estimate;
  truth.set(Joint::LShoulder,
            estimate[Joint::LShoulder] +
                torso * axes.transpose() * Eigen::Vector3d(0.1 * (arm.x() + 1.5), 0, 0));
  truth.set(Joint::Neck, estimate[Joint::Neck] +
                             torso * axes.transpose() * Eigen::Vector3d(0, 0, -0.5 * up.z()));
  return truth;
}

std::vector<PosePair> pairsOf(const char* motion, int frames) {
  std::vector<PosePair> pairs;
  for (const Skeleton& s : builtinMotion(motion, frames, 60).frames)
    pairs.push_back({s, truthFor(s)});
  return pairs;
}

double meanError(const std::vector<PosePair>& pairs, const JointRegressor* regressor) {
  double sum = 0;
  int n = 0;
  for (const PosePair& p : pairs) {
    const Skeleton e = regressor ? regressor->apply(p.estimate) : p.estimate;
    for (int k = 0; k < kNumJoints; ++k) sum += (e.position[k] - p.truth.position[k]).norm(), ++n;
  }
  return sum / n;
}

}  // namespace

TEST_CASE("the regressor learns an offset that follows the pose and corrects unseen poses",
          "[joint_map]") {
  // Learned on gestures and a combo, scored on a walk and the balance it never saw.
  std::vector<PosePair> train = pairsOf("gestures", 240);
  for (PosePair& p : pairsOf("combo", 240)) train.push_back(p);
  const JointRegressor r = fitJointRegressor(train, 1e-6);
  for (const char* motion : {"walk", "balance"}) {
    const std::vector<PosePair> test = pairsOf(motion, 200);
    const double before = meanError(test, nullptr), after = meanError(test, &r);
    INFO(motion << ": " << before << " -> " << after);
    CHECK(before > 0.002);
    CHECK(after < 0.1 * before);
  }
  // Only the joints asked for move: the neck keeps its error, the shoulder does not.
  const JointRegressor shoulder = fitJointRegressor(train, 1e-6, {Joint::LShoulder});
  const PosePair p = pairsOf("walk", 200)[120];
  const Skeleton moved = shoulder.apply(p.estimate);
  CHECK(moved[Joint::Neck] == p.estimate[Joint::Neck]);
  CHECK((moved[Joint::LShoulder] - p.truth[Joint::LShoulder]).norm() <
        0.1 * (p.estimate[Joint::LShoulder] - p.truth[Joint::LShoulder]).norm());
  // A fixed offset (the fixed table's job) is no offset that follows the pose: a regressor
  // learned on poses without error moves nothing.
  std::vector<PosePair> exact;
  for (const PosePair& p : train) exact.push_back({p.estimate, p.estimate});
  const JointRegressor none = fitJointRegressor(exact);
  CHECK(meanError(exact, &none) < 1e-9);
}

TEST_CASE("the regressor turns with the body and leaves out the frames the tracker lost",
          "[joint_map]") {
  std::vector<PosePair> train = pairsOf("gestures", 240);
  const JointRegressor r = fitJointRegressor(train);
  const Skeleton pose = builtinMotion("combo", 120, 60).frames[70];
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d t(1.0, -0.4, 0.0);
  Skeleton turned = pose;
  for (int k = 0; k < kNumJoints; ++k) turned.position[k] = R * pose.position[k] + t;
  const Skeleton a = r.apply(pose), b = r.apply(turned);
  for (int k = 0; k < kNumJoints; ++k) CHECK((R * a.position[k] + t - b.position[k]).norm() < 1e-9);

  // A quarter of the frames lost (every joint half a metre off): the fit is the same without them.
  std::vector<PosePair> lost = train;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (std::size_t i = 0; i < lost.size(); i += 4)
    for (int k = 0; k < kNumJoints; ++k)
      lost[i].truth.position[k] += 0.5 * Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  std::vector<PosePair> kept;
  for (std::size_t i = 0; i < train.size(); ++i)
    if (i % 4) kept.push_back(train[i]);
  CHECK((fitJointRegressor(lost).weights - fitJointRegressor(kept).weights).cwiseAbs().maxCoeff() <
        1e-9);
  // Too few frames to fit 43 weights.
  std::vector<PosePair> few(train.begin(), train.begin() + 10);
  CHECK_THROWS_WITH(fitJointRegressor(few), Catch::Contains("10 usable frames"));
  // A pose without a joint has no features and passes unchanged.
  Skeleton partial = pose;
  partial.valid[idx(Joint::RKnee)] = false;
  CHECK(r.apply(partial).position == partial.position);
}

TEST_CASE("the regressor's CSV reads back, and a bad file is named with its line", "[joint_map]") {
  const JointRegressor r = fitJointRegressor(pairsOf("gestures", 120));
  test::TempDir dir;
  r.write(dir.file("r.csv"));
  const JointRegressor back = JointRegressor::read(dir.file("r.csv"));
  CHECK((back.weights - r.weights).cwiseAbs().maxCoeff() <
        1e-5 * std::max(1.0, r.weights.cwiseAbs().maxCoeff()));
  // The same file with one weight spoilt on its fourth line, then with a row missing.
  std::ifstream in(dir.file("r.csv"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  auto writeLines = [&](const std::string& name, std::vector<std::string> l) {
    std::ofstream out(dir.file(name));
    for (const std::string& s : l) out << s << '\n';
  };
  std::vector<std::string> spoilt = lines;
  spoilt[3] = spoilt[3].substr(0, spoilt[3].rfind(',')) + ",x1";
  writeLines("spoilt.csv", spoilt);
  CHECK_THROWS_WITH(JointRegressor::read(dir.file("spoilt.csv")),
                    Catch::Contains("spoilt.csv") && Catch::Contains("line 4") &&
                        Catch::Contains("not a number"));
  std::vector<std::string> short_file(lines.begin(), lines.end() - 1);
  writeLines("short.csv", short_file);
  CHECK_THROWS_WITH(JointRegressor::read(dir.file("short.csv")), Catch::Contains("44 rows"));
  CHECK_THROWS_WITH(JointRegressor::read(dir.file("none.csv")), Catch::Contains("cannot open"));
}

TEST_CASE("pose.joint_offsets applies a regressor after the fixed offsets, and a bad file is named",
          "[joint_map]") {
  test::TempDir dir;
  const JointRegressor r = fitJointRegressor(pairsOf("gestures", 120));
  r.write(dir.file("reg.csv"));
  auto stage = builtinStages().create("pose.joint_offsets");
  stage->options().set("l_wrist", "-0.2 0.05 0");
  stage->options().set("regressor", "reg.csv");
  StageContext context;
  context.pipeline_dir = dir.path();
  stage->initialize(context);
  test::writeDataset(dir.file("ds"), test::ringRig(2), {});
  FrameContext frame(Dataset::open(dir.file("ds"))->frame(0));
  PosePayload in;
  in.pose = builtinMotion("walk", 20, 60).frames[12];
  JointOffsets fixed;
  fixed.offset[idx(Joint::LWrist)] = Eigen::Vector3d(-0.2, 0.05, 0);
  // The file's weights, as written (6 digits).
  const Skeleton want =
      JointRegressor::read(dir.file("reg.csv")).apply(applyJointOffsets(in.pose, fixed));
  const PosePayload out = std::get<PosePayload>(stage->process(in, frame));
  for (int k = 0; k < kNumJoints; ++k)
    CHECK((out.pose.position[k] - want.position[k]).norm() < 1e-12);
  CHECK((out.pose[Joint::LShoulder] - in.pose[Joint::LShoulder]).norm() > 0.005);
  stage->options().set("regressor", "missing.csv");
  CHECK_THROWS_WITH(stage->initialize(context),
                    Catch::Contains("regressor") && Catch::Contains("missing.csv"));
}

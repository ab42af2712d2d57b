#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "voxcap/motion/procedural_motion.h"
#include "voxcap/smoothing/pose_smoother.h"

using namespace voxcap;

namespace {

// A built-in walk at 60 fps (the truth), and the same with 1 cm of Gaussian jitter on every joint
// coordinate (a tracker's frame-to-frame noise).
struct Jittered {
  std::vector<PoseRow> truth, noisy;
};

Jittered jitteredWalk(int frames) {
  const Motion walk = builtinMotion("walk", frames, 60);
  std::mt19937 rng(3);
  std::normal_distribution<double> jitter(0.0, 0.01);
  Jittered out;
  for (int f = 0; f < frames; ++f) {
    out.truth.push_back({f, walk.frames[f]});
    Skeleton noisy = walk.frames[f];
    for (int j = 0; j < kNumJoints; ++j)
      noisy.set(static_cast<Joint>(j), noisy[static_cast<Joint>(j)] +
                                           Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)));
    out.noisy.push_back({f, noisy});
  }
  return out;
}

// Mean joint distance from the truth, and the mean joint acceleration (second difference, m per
// frame squared): the jitter.
double errorTo(const std::vector<PoseRow>& a, const std::vector<PoseRow>& truth) {
  double sum = 0;
  int n = 0;
  for (std::size_t r = 0; r < a.size(); ++r)
    if (a[r].pose.complete())
      for (int j = 0; j < kNumJoints; ++j, ++n)
        sum += (a[r].pose[static_cast<Joint>(j)] - truth[r].pose[static_cast<Joint>(j)]).norm();
  return sum / n;
}
double jitterOf(const std::vector<PoseRow>& a) {
  double sum = 0;
  int n = 0;
  for (std::size_t r = 1; r + 1 < a.size(); ++r)
    for (int j = 0; j < kNumJoints; ++j, ++n) {
      const Joint k = static_cast<Joint>(j);
      sum += (a[r + 1].pose[k] - 2 * a[r].pose[k] + a[r - 1].pose[k]).norm();
    }
  return sum / n;
}

}  // namespace

TEST_CASE("the offline smoother lowers the jitter and keeps the motion, without lag",
          "[smoothing]") {
  const Jittered w = jitteredWalk(240);
  const std::vector<PoseRow> smooth = smoothPoses(w.noisy, 60, {6.0, false});
  CAPTURE(errorTo(w.noisy, w.truth), errorTo(smooth, w.truth), jitterOf(w.noisy), jitterOf(smooth),
          jitterOf(w.truth));
  CHECK(jitterOf(smooth) < 0.2 * jitterOf(w.noisy));
  CHECK(errorTo(smooth, w.truth) < 0.6 * errorTo(w.noisy, w.truth));
  // Zero phase: the mean position of every joint is kept to a millimetre.
  for (int j = 0; j < kNumJoints; ++j) {
    Eigen::Vector3d raw = Eigen::Vector3d::Zero(), out = Eigen::Vector3d::Zero();
    for (std::size_t r = 0; r < smooth.size(); ++r)
      raw += w.noisy[r].pose[static_cast<Joint>(j)], out += smooth[r].pose[static_cast<Joint>(j)];
    CHECK((raw - out).norm() / smooth.size() < 0.001);
  }
}

TEST_CASE("the online smoother uses no later frame: it lowers the jitter and lags a little",
          "[smoothing]") {
  const Jittered w = jitteredWalk(240);
  const std::vector<PoseRow> online = smoothPoses(w.noisy, 60, {6.0, true});
  CHECK(jitterOf(online) < 0.3 * jitterOf(w.noisy));
  // Causal: frame k's output is the same whatever the frames after it.
  std::vector<PoseRow> cut(w.noisy.begin(), w.noisy.begin() + 100);
  const std::vector<PoseRow> online_cut = smoothPoses(cut, 60, {6.0, true});
  for (int j = 0; j < kNumJoints; ++j)
    CHECK((online_cut[99].pose[static_cast<Joint>(j)] - online[99].pose[static_cast<Joint>(j)])
              .norm() < 1e-12);
  // The one-frame-at-a-time class gives the same poses.
  OnlinePoseSmoother live(60, 6.0);
  for (std::size_t r = 0; r < w.noisy.size(); ++r) {
    const Skeleton p = live.next(w.noisy[r].pose);
    CHECK((p[Joint::LWrist] - online[r].pose[Joint::LWrist]).norm() < 1e-12);
  }
}

TEST_CASE("frames without a pose split the motion; a bad cut-off is named", "[smoothing]") {
  Jittered w = jitteredWalk(120);
  w.noisy[60].pose = Skeleton();
  const std::vector<PoseRow> smooth = smoothPoses(w.noisy, 60, {6.0, false});
  CHECK_FALSE(smooth[60].pose.complete());
  CHECK(smooth[59].pose.complete());
  CHECK(errorTo(smooth, w.truth) < errorTo(w.noisy, w.truth));
  CHECK_THROWS_WITH(smoothPoses(w.noisy, 60, {40.0, false}),
                    Catch::Contains("cut-off") && Catch::Contains("half the frame rate"));
}

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "scene.h"
#include "voxcap/eval/pose_error.h"

using namespace voxcap;

namespace {
Skeleton fullPose(double shift_x) {
  Skeleton s;
  for (int j = 0; j < kNumJoints; ++j)
    s.set(static_cast<Joint>(j), {0.05 * j + shift_x, 0.1, 0.1 * j});
  return s;
}
std::vector<PoseRow> track(int frames, double shift_x) {
  std::vector<PoseRow> rows;
  for (int f = 0; f < frames; ++f) rows.push_back({f, fullPose(shift_x)});
  return rows;
}
}  // namespace

TEST_CASE("every joint offset by 10 mm gives 10.0 mm (Eq. 7)", "[eval]") {
  const EvalResult r = evaluatePoses(track(20, 0.0), track(20, 0.010));
  CHECK(r.frames_evaluated == 20);
  CHECK(r.frames_missing == 0);
  CHECK(r.mean_mm == Approx(10.0).epsilon(1e-9));
  CHECK(r.p95_mm == Approx(10.0).epsilon(1e-9));
  CHECK(r.frac_under_50mm == 1.0);
  for (double j : r.joint_mean_mm) CHECK(j == Approx(10.0));
}

TEST_CASE("the error is the mean over joints, not the sum", "[eval]") {
  Skeleton truth = fullPose(0), est = fullPose(0);
  est.set(Joint::LWrist, truth[Joint::LWrist] + Eigen::Vector3d(0, 0, 0.150));
  CHECK(poseErrorMm(truth, est) == Approx(150.0 / 15));
}

TEST_CASE("empty truth cells are skipped, not counted as zero", "[eval]") {
  auto truth = track(3, 0.0);
  auto est = track(3, 0.0);
  // Frame 1: the truth lacks the head; the estimate's head is far off, which must not count.
  truth[1].pose.valid[idx(Joint::Head)] = false;
  est[1].pose.set(Joint::Head, {5, 5, 5});
  // Frame 2: the truth has nothing at all (as HumanEva-II S4 298-337): the frame is not evaluated.
  truth[2].pose = Skeleton();
  const EvalResult r = evaluatePoses(truth, est);
  CHECK(r.frames_evaluated == 2);
  CHECK(r.frames.size() == 2);
  CHECK(r.mean_mm == Approx(0.0).margin(1e-9));
  CHECK(r.frames[1].joints_used == 14);
}

TEST_CASE("frames missing from the estimate are counted separately", "[eval]") {
  auto truth = track(10, 0.0);
  auto est = track(10, 0.020);
  est.erase(est.begin() + 3);  // no row
  est[5].pose = Skeleton();    // an empty row
  const EvalResult r = evaluatePoses(truth, est);
  CHECK(r.frames_missing == 2);
  CHECK(r.frames_evaluated == 8);
  CHECK(r.mean_mm == Approx(20.0));
  // An estimate with no pose at all says so instead of printing "nan mm".
  const EvalResult none = evaluatePoses(truth, {});
  CHECK(none.frames_missing == 10);
  CHECK_THAT(evalSummaryText(none),
             Catch::Contains("no frame to compare") && !Catch::Contains("nan"));
}

TEST_CASE("percentiles and thresholds", "[eval]") {
  CHECK(percentile({1, 2, 3, 4, 5}, 50) == 3);
  CHECK(percentile({0, 10}, 95) == Approx(9.5));
  CHECK(std::isnan(percentile({}, 50)));
  std::vector<PoseRow> truth = track(4, 0.0), est;
  for (int f = 0; f < 4; ++f) est.push_back({f, fullPose(0.030 * (f + 1))});  // 30, 60, 90, 120 mm
  const EvalResult r = evaluatePoses(truth, est);
  CHECK(r.frac_under_50mm == Approx(0.25));
  CHECK(r.frac_under_100mm == Approx(0.75));
  CHECK(r.max_mm == Approx(120));
}

TEST_CASE("eval writes eval.json, per_frame.csv and PNG plots", "[eval]") {
  test::TempDir dir;
  const EvalResult r = evaluatePoses(track(30, 0.0), track(30, 0.005));
  writeEvalOutputs(r, dir.path());
  std::ifstream in(dir.file("eval.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["mean_mm"].get<double>() == Approx(5.0));
  CHECK(j["per_joint_mean_mm"]["l_knee"].get<double>() == Approx(5.0));
  std::ifstream csv(dir.file("per_frame.csv"));
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  CHECK(lines == 31);
  const cv::Mat plot = cv::imread(dir.file("error_over_frames.png"));
  REQUIRE_FALSE(plot.empty());
  CHECK(plot.cols == 900);
  CHECK_FALSE(cv::imread(dir.file("per_joint.png")).empty());
}

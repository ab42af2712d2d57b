#include "voxcap/eval/pose_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "voxcap/io/atomic_file.h"
#include "voxcap/plot/line_plot.h"

namespace voxcap {
namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double poseErrorMm(const Skeleton& truth, const Skeleton& estimate, int* joints_used) {
  double sum = 0;
  int n = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    if (!truth.valid[j] || !estimate.valid[j]) continue;
    sum += (truth.position[j] - estimate.position[j]).norm() * 1000.0;
    ++n;
  }
  if (joints_used) *joints_used = n;
  return n > 0 ? sum / n : kNaN;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(p, 0.0, 100.0) / 100.0 * (values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - lo) * (values[hi] - values[lo]);
}

EvalResult evaluatePoses(const std::vector<PoseRow>& truth, const std::vector<PoseRow>& estimate) {
  std::map<int, const Skeleton*> by_frame;
  for (const PoseRow& r : estimate) by_frame[r.frame] = &r.pose;

  EvalResult res;
  std::array<double, kNumJoints> joint_sum{};
  std::array<int, kNumJoints> joint_n{};
  std::vector<double> errors;
  for (const PoseRow& t : truth) {
    if (t.pose.empty()) continue;  // no truth at all for this frame (e.g. HumanEva-II S4 298-337)
    FrameError fe;
    fe.frame = t.frame;
    fe.joint_mm.fill(kNaN);
    const auto it = by_frame.find(t.frame);
    if (it != by_frame.end()) {
      fe.mean_mm = poseErrorMm(t.pose, *it->second, &fe.joints_used);
      for (int j = 0; j < kNumJoints; ++j) {
        if (!t.pose.valid[j] || !it->second->valid[j]) continue;
        fe.joint_mm[j] = (t.pose.position[j] - it->second->position[j]).norm() * 1000.0;
        joint_sum[j] += fe.joint_mm[j];
        ++joint_n[j];
      }
    }
    if (fe.joints_used == 0) {
      fe.missing = true;
      fe.mean_mm = kNaN;
      ++res.frames_missing;
    } else {
      errors.push_back(fe.mean_mm);
    }
    res.frames.push_back(fe);
  }
  res.frames_evaluated = static_cast<int>(errors.size());
  for (int j = 0; j < kNumJoints; ++j)
    res.joint_mean_mm[j] = joint_n[j] ? joint_sum[j] / joint_n[j] : kNaN;
  if (errors.empty()) {
    res.mean_mm = res.median_mm = res.p95_mm = res.max_mm = kNaN;
    return res;
  }
  double sum = 0;
  int under50 = 0, under100 = 0;
  for (double e : errors) {
    sum += e;
    under50 += e < 50.0;
    under100 += e < 100.0;
  }
  res.mean_mm = sum / errors.size();
  res.median_mm = percentile(errors, 50);
  res.p95_mm = percentile(errors, 95);
  res.max_mm = *std::max_element(errors.begin(), errors.end());
  res.frac_under_50mm = static_cast<double>(under50) / errors.size();
  res.frac_under_100mm = static_cast<double>(under100) / errors.size();
  return res;
}

namespace {

nlohmann::json numberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

}  // namespace

std::string evalSummaryText(const EvalResult& r) {
  char buf[512];
  if (r.frames_evaluated == 0) {
    std::snprintf(
        buf, sizeof(buf),
        "Eq. (7): no frame to compare (the estimate has no pose where the truth has one); "
        "%d frames missing from the estimate",
        r.frames_missing);
    return buf;
  }
  std::snprintf(
      buf, sizeof(buf),
      "Eq. (7) mean error %.1f mm over %d frames (median %.1f, p95 %.1f, max %.1f mm); "
      "%.0f%% of frames under 50 mm, %.0f%% under 100 mm; %d frames missing from the estimate",
      r.mean_mm, r.frames_evaluated, r.median_mm, r.p95_mm, r.max_mm, 100 * r.frac_under_50mm,
      100 * r.frac_under_100mm, r.frames_missing);
  return buf;
}

void writeEvalOutputs(const EvalResult& r, const std::string& out_dir) {
  namespace fs = std::filesystem;
  createOutputFolder(out_dir);
  nlohmann::json j;
  j["metric"] = "mean Euclidean joint error, paper Eq. (7), millimetres";
  j["frames_evaluated"] = r.frames_evaluated;
  j["frames_missing"] = r.frames_missing;
  j["mean_mm"] = numberOrNull(r.mean_mm);
  j["median_mm"] = numberOrNull(r.median_mm);
  j["p95_mm"] = numberOrNull(r.p95_mm);
  j["max_mm"] = numberOrNull(r.max_mm);
  j["frac_under_50mm"] = r.frac_under_50mm;
  j["frac_under_100mm"] = r.frac_under_100mm;
  nlohmann::json per_joint = nlohmann::json::object();
  for (int k = 0; k < kNumJoints; ++k)
    per_joint[jointName(static_cast<Joint>(k))] = numberOrNull(r.joint_mean_mm[k]);
  j["per_joint_mean_mm"] = per_joint;
  writeTextFile((fs::path(out_dir) / "eval.json").string(), j.dump(2) + "\n");

  std::string csv = "frame,error_mm,joints_used,missing";
  for (int k = 0; k < kNumJoints; ++k)
    csv += std::string(",") + jointName(static_cast<Joint>(k)) + "_mm";
  csv += "\n";
  char buf[64];
  for (const FrameError& f : r.frames) {
    csv += std::to_string(f.frame) + ",";
    if (!f.missing) {
      std::snprintf(buf, sizeof(buf), "%.3f", f.mean_mm);
      csv += buf;
    }
    csv += "," + std::to_string(f.joints_used) + "," + (f.missing ? "1" : "0");
    for (double v : f.joint_mm) {
      csv += ",";
      if (std::isfinite(v)) {
        std::snprintf(buf, sizeof(buf), "%.3f", v);
        csv += buf;
      }
    }
    csv += "\n";
  }
  writeTextFile((fs::path(out_dir) / "per_frame.csv").string(), csv);

  // Fig. 10 style: error over frames.
  std::vector<double> x, y;
  for (const FrameError& f : r.frames) {
    x.push_back(f.frame);
    y.push_back(f.mean_mm);
  }
  LinePlot plot("Mean joint error per frame (Eq. 7)", "frame", "error [mm]");
  plot.addLine(x, y, cv::Scalar(180, 80, 20), "estimate");
  if (std::isfinite(r.mean_mm))
    plot.addHorizontal(r.mean_mm, cv::Scalar(40, 40, 200), "sequence mean");
  plot.savePng((fs::path(out_dir) / "error_over_frames.png").string());

  std::vector<double> bars(r.joint_mean_mm.begin(), r.joint_mean_mm.end());
  std::vector<std::string> names;
  for (int k = 0; k < kNumJoints; ++k) names.push_back(jointName(static_cast<Joint>(k)));
  LinePlot joints("Mean error per joint", "joint", "error [mm]");
  joints.addBars(bars, names, cv::Scalar(180, 120, 60));
  joints.savePng((fs::path(out_dir) / "per_joint.png").string());
}

}  // namespace voxcap

#pragma once
// The paper's evaluation (Sec. 5, Eq. (7)): the mean Euclidean distance over the available joints,
// in millimetres, per frame and over a sequence, plus the summaries a user wants next to it.

#include <array>
#include <string>
#include <vector>

#include "voxcap/io/joints_csv.h"

namespace voxcap {

struct FrameError {
  int frame = 0;
  bool missing = false;  // the truth has joints here but the estimate has none of them
  int joints_used = 0;   // joints present in both truth and estimate
  double mean_mm = 0.0;  // Eq. (7) over joints_used (NaN when missing)
  std::array<double, kNumJoints> joint_mm;  // NaN where not available
};

struct EvalResult {
  std::vector<FrameError> frames;  // one per truth frame that has at least one joint
  int frames_evaluated = 0;        // frames with an error value
  int frames_missing = 0;          // truth frames the estimate did not give
  double mean_mm = 0.0;            // mean of the per-frame Eq. (7) errors
  double median_mm = 0.0;
  double p95_mm = 0.0;
  double max_mm = 0.0;
  double frac_under_50mm = 0.0;  // of evaluated frames
  double frac_under_100mm = 0.0;
  std::array<double, kNumJoints> joint_mean_mm;  // NaN for a joint never evaluated
};

// Eq. (7): error of `estimate` against `truth`. Empty truth cells are skipped; estimate frames with
// no usable joint count as missing, not as zero or as a huge error.
EvalResult evaluatePoses(const std::vector<PoseRow>& truth, const std::vector<PoseRow>& estimate);

// Eq. (7) for one frame: mean distance in mm over the joints valid in both; NaN if none.
double poseErrorMm(const Skeleton& truth, const Skeleton& estimate, int* joints_used = nullptr);

// Percentile (0..100) with linear interpolation; NaN for an empty list.
double percentile(std::vector<double> values, double p);

// Outputs of `voxcap eval`: eval.json, per_frame.csv and error_over_frames.png / per_joint.png.
void writeEvalOutputs(const EvalResult& result, const std::string& out_dir);
std::string evalSummaryText(const EvalResult& result);

}  // namespace voxcap

#pragma once
// Smoothing of a tracked motion, as biomechanics tools filter marker trajectories (Winter,
// "Biomechanics and Motor Control of Human Movement"): a second-order Butterworth
// low-pass on every joint coordinate. Offline it runs forwards and then backwards (zero phase, no
// lag; the cut-off corrected for the two passes); online it runs forwards only, each frame from
// the frames before it (no look-ahead, for live use; it lags). Frames without a complete pose split
// the motion into runs, each smoothed on its own.

#include <vector>

#include "voxcap/io/joints_csv.h"

namespace voxcap {

struct SmoothOptions {
  double cutoff_hz = 6.0;  // the -3 dB frequency; human movement is mostly under 6 Hz (Winter)
  bool online = false;     // forwards only (causal), else forwards and backwards
};

// `rows` in frame order at `fps`; throws voxcap::Error for a cut-off not below half of `fps`.
std::vector<PoseRow> smoothPoses(const std::vector<PoseRow>& rows, double fps,
                                 const SmoothOptions& options = {});

// Online, one frame at a time: the filter state per joint coordinate.
class OnlinePoseSmoother {
 public:
  OnlinePoseSmoother(double fps, double cutoff_hz);
  // The smoothed pose of the next frame; an incomplete pose restarts the filter (and is returned
  // as it is).
  Skeleton next(const Skeleton& pose);

 private:
  double a0_, a1_, a2_, b1_, b2_;
  bool started_ = false;
  std::vector<double> x1_, x2_, y1_, y2_;  // the two previous inputs and outputs
};

}  // namespace voxcap

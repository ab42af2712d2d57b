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

// One second-order low-pass section and its state:
//   y[n] = a0 x[n] + a1 x[n-1] + a2 x[n-2] + b1 y[n-1] + b2 y[n-2].
struct LowPassSection {
  double a0 = 1, a1 = 0, a2 = 0, b1 = 0, b2 = 0;
  double x1 = 0, x2 = 0, y1 = 0, y2 = 0;          // the two previous inputs and outputs
  void rest(double x) { x1 = x2 = y1 = y2 = x; }  // as if it had seen `x` for ever
  double step(double x) {
    const double y = a0 * x + a1 * x1 + a2 * x2 + b1 * y1 + b2 * y2;
    x2 = x1, x1 = x, y2 = y1, y1 = y;
    return y;
  }
};

// Online, one frame at a time: a section per joint coordinate.
class OnlinePoseSmoother {
 public:
  OnlinePoseSmoother(double fps, double cutoff_hz);
  // The smoothed pose of the next frame; an incomplete pose restarts the filter (and is returned
  // as it is).
  Skeleton next(const Skeleton& pose);

 private:
  bool started_ = false;
  std::vector<LowPassSection> sections_;  // joint j's axis a at 3 j + a
};

}  // namespace voxcap

#include "voxcap/smoothing/pose_smoother.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "voxcap/core/error.h"

namespace voxcap {
namespace {

// Two passes of a second-order Butterworth filter attenuate more than one: each pass's cut-off
// (its pre-warped angular frequency) is divided by this so that the two together are -3 dB at the
// asked one (Winter: (2^(1/passes) - 1)^(1/4)).
const double kTwoPassCorrection = std::pow(std::sqrt(2.0) - 1.0, 0.25);

// The Butterworth section's coefficients (bilinear transform, pre-warped), its state at zero.
LowPassSection butterworth(double fps, double cutoff_hz, double correction = 1.0) {
  if (!(cutoff_hz > 0) || !(cutoff_hz < 0.5 * fps)) {
    char text[160];
    std::snprintf(text, sizeof(text),
                  "smoothing cut-off %g Hz must lie between 0 and half the frame rate (%g Hz)",
                  cutoff_hz, 0.5 * fps);
    throw Error(text);
  }
  const double wc = std::tan(M_PI * cutoff_hz / fps) / correction;
  const double k1 = std::sqrt(2.0) * wc, k2 = wc * wc;
  LowPassSection c;
  c.a0 = k2 / (1 + k1 + k2);
  c.a1 = 2 * c.a0;
  c.a2 = c.a0;
  const double k3 = 2 * c.a0 / k2;
  c.b1 = -2 * c.a0 + k3;
  c.b2 = 1 - 2 * c.a0 - k3;
  return c;
}

// One forward pass over `x`, started at rest on its first value (no transient from zero).
std::vector<double> pass(const std::vector<double>& x, LowPassSection c) {
  std::vector<double> y(x.size());
  c.rest(x.front());
  for (std::size_t n = 0; n < x.size(); ++n) y[n] = c.step(x[n]);
  return y;
}

// Forwards and backwards, the ends extended by point reflection (so that a trend runs on through
// the ends instead of the filter settling from a step there).
std::vector<double> zeroPhase(const std::vector<double>& x, const LowPassSection& c, int pad) {
  const int n = static_cast<int>(x.size());
  pad = std::min(pad, n - 1);
  std::vector<double> ext;
  ext.reserve(n + 2 * pad);
  for (int k = pad; k >= 1; --k) ext.push_back(2 * x.front() - x[k]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (int k = 1; k <= pad; ++k) ext.push_back(2 * x.back() - x[n - 1 - k]);
  std::vector<double> y = pass(ext, c);
  std::reverse(y.begin(), y.end());
  y = pass(y, c);
  std::reverse(y.begin(), y.end());
  return std::vector<double>(y.begin() + pad, y.begin() + pad + n);
}

}  // namespace

std::vector<PoseRow> smoothPoses(const std::vector<PoseRow>& rows, double fps,
                                 const SmoothOptions& options) {
  const LowPassSection c =
      butterworth(fps, options.cutoff_hz, options.online ? 1.0 : kTwoPassCorrection);
  // The reflected ends: a period of the cut-off.
  const int pad = static_cast<int>(std::ceil(fps / options.cutoff_hz));
  std::vector<PoseRow> out = rows;
  std::size_t start = 0;
  while (start < rows.size()) {
    // A run: consecutive frames, each with a complete pose.
    if (!rows[start].pose.complete()) {
      ++start;
      continue;
    }
    std::size_t end = start + 1;
    while (end < rows.size() && rows[end].pose.complete() &&
           rows[end].frame == rows[end - 1].frame + 1)
      ++end;
    if (end - start >= 3)
      for (int j = 0; j < kNumJoints; ++j)
        for (int axis = 0; axis < 3; ++axis) {
          std::vector<double> x;
          for (std::size_t r = start; r < end; ++r)
            x.push_back(rows[r].pose[static_cast<Joint>(j)][axis]);
          const std::vector<double> y = options.online ? pass(x, c) : zeroPhase(x, c, pad);
          for (std::size_t r = start; r < end; ++r) {
            Eigen::Vector3d p = out[r].pose[static_cast<Joint>(j)];
            p[axis] = y[r - start];
            out[r].pose.set(static_cast<Joint>(j), p);
          }
        }
    start = end;
  }
  return out;
}

OnlinePoseSmoother::OnlinePoseSmoother(double fps, double cutoff_hz)
    : sections_(3 * kNumJoints, butterworth(fps, cutoff_hz)) {}

Skeleton OnlinePoseSmoother::next(const Skeleton& pose) {
  if (!pose.complete()) {
    started_ = false;
    return pose;
  }
  Skeleton out = pose;
  for (int j = 0; j < kNumJoints; ++j) {
    const Eigen::Vector3d& x = pose[static_cast<Joint>(j)];
    Eigen::Vector3d y;
    for (int axis = 0; axis < 3; ++axis) {
      LowPassSection& section = sections_[3 * j + axis];
      if (!started_) section.rest(x[axis]);
      y[axis] = section.step(x[axis]);
    }
    out.set(static_cast<Joint>(j), y);
  }
  started_ = true;
  return out;
}

}  // namespace voxcap

#pragma once
// Keeps a thinned copy of the carved voxels of every Nth frame while a run goes, for the report's
// 3D view (viewer_page.h). Surface voxels are kept when the cloud is classified, and a hull with
// more than a cap is thinned to one voxel per d^3 block; N grows with the run's length so that
// the hulls stay within a byte budget whatever the number of frames.

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <vector>

#include "voxcap/pipeline/stage.h"

namespace voxcap {

struct FrameHull {
  int frame = 0;
  double point_size = 0.0;  // metres: the voxel size times the thinning factor
  std::vector<Eigen::Vector3f> points;
};

struct HullRecorderOptions {
  // Points kept per frame at most (6 bytes each in the page's data).
  std::size_t max_points = 2000;
  // Bytes of hull data for the whole run at most; frames are skipped evenly to stay within it.
  std::size_t budget_bytes = 12u << 20;
};

class HullRecorder {
 public:
  // `frames_expected`: how many frames the run will give, to spread the budget over them.
  explicit HullRecorder(int frames_expected, HullRecorderOptions options = {});

  // One frame's stages' outputs: keeps the frame's voxel cloud if it has one and the frame is due.
  void observe(int frame, const FrameContext& context);
  // observe() as a RunOptions::frame_observers entry; the recorder must outlive the run.
  std::function<void(int, const FrameContext&)> observer();

  int every() const { return every_; }
  const std::vector<FrameHull>& hulls() const { return hulls_; }

 private:
  HullRecorderOptions options_;
  int every_ = 1;
  int seen_ = 0;
  std::vector<FrameHull> hulls_;
};

// The voxels of `cloud` thinned as the recorder does: its surface voxels if any are classified,
// then one voxel per d^3 block of cells, with the smallest d that leaves at most `max_points`.
FrameHull thinHull(int frame, const CloudPayload& cloud, std::size_t max_points);

}  // namespace voxcap

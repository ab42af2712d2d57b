#pragma once
// Shape-from-silhouette (paper Sec. 3.2) over the look-up table, coarse to fine:
//  1. per camera, an integral image of the mask;
//  2. per block, the mask pixels inside the block's rectangle decide at once whether the block is
//     empty (too few cameras see any foreground there) or full (enough cameras see only
//     foreground);
//  3. only the remaining blocks test their voxels, with an early exit once the vote is decided.
// A camera without a mask for the frame is left out: the vote is over the cameras present.

#include <opencv2/core.hpp>
#include <vector>

#include "voxcap/carving/lookup_table.h"
#include "voxcap/core/voxel_point.h"

namespace voxcap {

struct CarveStats {
  int cameras_used = 0;
  int views_required = 0;
  int blocks_empty = 0;
  int blocks_full = 0;
  int blocks_refined = 0;
};

// Cameras whose silhouette must contain a voxel: min_views <= 0 means all present ones; otherwise
// min(min_views, present), so up to (present - min_views) cameras may disagree.
int viewsRequired(int min_views, int cameras_present);

// Labelled carving: a kept voxel takes the label its projections agree on, by majority over the
// cameras whose label image has a part (> 0) at its pixel; a tie goes to the lowest part id (so
// head before torso before limbs); no vote at all leaves label 0.
class Carver {
 public:
  explicit Carver(const LookupTable& table) : table_(table) {}

  // masks: one per rig camera (CV_8UC1, > 0 = person; an empty Mat leaves the camera out).
  // labels: empty, or one CV_8UC1 image of part ids per camera. Output: voxel centres with labels.
  void carve(const std::vector<cv::Mat>& masks, const std::vector<cv::Mat>& labels, int min_views,
             LabelledCloud& out, CarveStats* stats = nullptr) const;

 private:
  const LookupTable& table_;
};

// Reference carver for benchmarks and tests: projects every voxel through the full camera model.
void carveNaive(const Rig& rig, const VoxelGrid& grid, const std::vector<cv::Mat>& masks,
                int min_views, LabelledCloud& out);

}  // namespace voxcap

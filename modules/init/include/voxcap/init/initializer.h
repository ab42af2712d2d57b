#pragma once
// Automatic model initialisation (paper Sec. 3), the steps chained:
//  1-2. 2D skeleton and pixel classification in every view where they succeed;
//  3.   which silhouette: the view where the body is most spread out (arms and legs farthest from
//       the torso axis, relative to body height): the paper's "one appropriate silhouette". Only
//       that view labels voxels, so that image-left and image-right limbs stay consistent;
//  4.   labelled voxels through the carving stage's labelled mode (the other views carve only);
//  5.   sides resolved in 3D (the feet point forwards), for the arms and the legs apart; then every
//       view whose body is nearly as spread out labels its silhouette too, its image sides matched
//       to the subject's sides by projecting the 3D left and right arms (legs), and the voxels are
//       carved again with all those views voting (majority); then the initial 3D pose and the
//       subject's body model.
// The result says why when it fails, so the caller can try the next frame (Step 6).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "voxcap/carving/lookup_table.h"
#include "voxcap/init/init_checks.h"
#include "voxcap/init/pose3d.h"
#include "voxcap/init/sides.h"
#include "voxcap/init/region_model.h"
#include "voxcap/pipeline/payload.h"

namespace voxcap {

struct InitOptions {
  Skeleton2dOptions skeleton2d;
  VoxelGrid grid;          // the carving grid (CloudPayload::grid)
  InitCheckLimits limits;  // the standing checks asked of the 3D pose
  bool multi_view = true;  // after the sides are known, every well-spread view votes on labels
};

// Swaps left and right part ids of the arms, the legs or both in a label image.
cv::Mat mirrorLabels(const cv::Mat& labels, LimbSides which);

struct InitResult {
  bool ok = false;
  std::string reason;
  InitCheck check =
      InitCheck::PaperSteps;  // a standing check (init_checks.h) when that refused the 3D pose
  int view = -1;              // the camera whose silhouette labelled the voxels
  Skeleton pose;
  BodyModel model;
  double height = 0;
  std::vector<Skeleton2d> views;  // per camera (ok or not)
  cv::Mat labels;                 // labelled silhouette of the chosen view
  LabelledCloud::Ptr voxels;      // labelled voxels
  // The left-right axis, for the body fit (bodyFitAcross, sides.h): the feet's, else the chest's
  // near the pose's shoulder and hip line, else none.
  std::optional<Eigen::Vector3d> across;
};

class Initializer {
 public:
  Initializer(const Rig& rig, const InitOptions& options, const std::string& cache_dir);
  InitResult run(const SilhouetteSet& silhouettes) const;
  // DT map, torso mask, region overlay and labelled silhouette (PNG), labelled voxels (PCD).
  static void dump(const InitResult& result, int frame, const std::string& dir);

 private:
  // Labelled carving (`labels`: per camera, empty where a view does not vote), keeping the
  // subject's own connected component (components.h: the visual hull's phantom islands go).
  void carveSubject(const std::vector<cv::Mat>& masks, const std::vector<cv::Mat>& labels,
                    LabelledCloud& voxels) const;
  // Step 5's vote: per camera, the labelled silhouette of every view nearly as spread out as the
  // chosen one, its image sides matched to the subject's by projecting the left and right arms,
  // thighs and shins of `voxels` (sides resolved); empty for the others. The chosen view's as it
  // is where it cannot be matched, and without multi_view.
  std::vector<cv::Mat> sideMatchedLabels(const InitResult& r, const LabelledCloud& voxels) const;

  Rig rig_;
  InitOptions options_;
  std::shared_ptr<LookupTable> table_;
};

}  // namespace voxcap

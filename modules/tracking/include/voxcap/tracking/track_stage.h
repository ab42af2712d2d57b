#pragma once
// Stage `track.hierarchical` (pose -> pose): takes the initial pose from `init.silhouette` and
// tracks every later frame on the labelled cloud of the frame (paper Sec. 4). When the fitness falls
// below `reinit_fitness`, it re-initialises with the same initialiser as the init stage and logs it.
// A frame with (almost) no voxels gives an empty pose; tracking resumes when the subject returns.

#include <memory>

#include "voxcap/init/initializer.h"
#include "voxcap/pipeline/stage.h"
#include "voxcap/tracking/tracker.h"

namespace voxcap {

class TrackStage : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::Pose; }
  PayloadType outputType() const override { return PayloadType::Pose; }

 protected:
  void declareOptions(Options& options) override;
  void checkOptions() const override;
  void prepare(const StageContext& context) override;
  Payload run(const Payload& input, FrameContext& frame) override;

  std::string saveState() const override;
  void restoreState(const std::string& state) override;

 private:
  // The frame's silhouette rays for the articulated fit (silhouette_rays.h).
  std::vector<Ray> rays(const FrameContext& frame) const;
  // `rays`: the frame's silhouette rays, computed once a frame.
  PosePayload refineInitial(const PosePayload& initial, const FrameContext& frame, const std::vector<Ray>& rays);
  // `from_template`: when the paper's initialisation fails, try the standing template (template_init.h).
  PosePayload reinitialise(const FrameContext& frame, double voxel_size, int frame_index, const std::vector<Ray>& rays,
                           bool from_template = false);
  void dumpFrame(const TrackResult& result, const FrameContext& frame, const Skeleton& pose, int frame_index) const;

  std::string labelling_, limb_estimator_;
  bool constant_velocity_ = false, global_fit_ = false, articulated_fit_ = true, surface_for_limbs_ = true;
  double fault_ratio_ = 0.6, fault_cover_ = 0.8;
  int fault_frames_ = 15, reinit_after_faults_ = 5, reinit_retry_frames_ = 5;
  double reinit_fitness_ = 0.37, max_pair_distance_ = 0.08, head_search_ = 0.12, torso_delta_ = 0.1;
  int icp_iterations_ = 4, refine_passes_ = 3;
  StageContext context_;
  std::unique_ptr<HierarchicalTracker> tracker_;
  std::unique_ptr<Initializer> initializer_;
  double init_voxel_size_ = 0;
  bool lost_ = false;
  int retry_wait_ = 0;  // frames before the next re-initialisation attempt may be made
};

}  // namespace voxcap

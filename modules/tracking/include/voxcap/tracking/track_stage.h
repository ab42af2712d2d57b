#pragma once
// Stage `track.hierarchical` (pose -> pose): takes the initial pose from `init.silhouette` and
// tracks every later frame on the labelled cloud of the frame (paper Sec. 4). When the fitness
// falls below `reinit_fitness`, it re-initialises with the same initialiser as the init stage and
// logs it. A frame with (almost) no voxels gives an empty pose; tracking resumes when the subject
// returns.

#include <memory>

#include "voxcap/init/init_attempt.h"
#include "voxcap/pipeline/stage.h"
#include "voxcap/tracking/tracker.h"

namespace voxcap {

class TrackStage : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::Pose; }
  PayloadType outputType() const override { return PayloadType::Pose; }
  std::vector<PayloadType> reads() const override {
    return {PayloadType::Cloud, PayloadType::SilhouetteSet};
  }

 protected:
  void declareOptions(Options& options) override;
  void checkOptions() const override;
  void prepare(const StageContext& context) override;
  Payload run(const Payload& input, FrameContext& frame) override;

  std::string saveState() const override;
  void restoreState(const std::string& state) override;

 private:
  // The frame's silhouette rays for the articulated fit (silhouette_rays.h).
  std::vector<Ray> frameRays(const FrameContext& frame) const;
  // The initial skeleton corrected against the same frame's voxels: a few tracking passes.
  PosePayload refineInitial(const PosePayload& initial, const CloudPayload& cloud,
                            const std::vector<Ray>& rays);
  // `from_template`: when the paper's initialisation fails, try the standing template
  // (template_init.h).
  PosePayload reinitialise(const FrameContext& frame, const std::vector<Ray>& rays,
                           bool from_template = false);
  void dumpFrame(const TrackResult& result, const FrameContext& frame, const Skeleton& pose,
                 int frame_index) const;

  TrackerOptions tracker_options_;
  InitAttemptOptions attempt_options_;
  std::string labelling_, limb_estimator_;
  double max_pair_distance_ = 0;
  int reinit_after_faults_ = 0, reinit_retry_frames_ = 0, refine_passes_ = 0;
  std::string reinit_start_;  // paper | detection (parseInitStart)
  std::string arm_prior_;     // the arm pose prior's CSV, relative to the pipeline's folder
  InitStart reinit_kind_ = InitStart::Paper;
  double reinit_fitness_ = 0;
  StageContext context_;
  std::unique_ptr<HierarchicalTracker> tracker_;
  std::unique_ptr<InitAttempt> attempt_;
  bool lost_ = false;
  int retry_wait_ = 0;  // frames before the next re-initialisation attempt may be made
};

}  // namespace voxcap

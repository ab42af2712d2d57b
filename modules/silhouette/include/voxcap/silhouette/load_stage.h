#pragma once
// Stage `silhouette.load`: the dataset's silhouette masks as a silhouette set (frame set -> silhouette
// set). A camera without a readable mask for the frame is left out; too few cameras fail the frame.
// A camera gone dark (an all-empty mask, or next to empty, while at least two other cameras see the
// subject) is left out too: carving with it would remove the whole subject.

#include <vector>

#include "voxcap/pipeline/stage.h"

namespace voxcap {

class SilhouetteLoadStage : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::FrameSet; }
  PayloadType outputType() const override { return PayloadType::SilhouetteSet; }

 protected:
  void declareOptions(Options& options) override;
  void checkOptions() const override;
  void prepare(const StageContext& context) override;
  Payload run(const Payload& input, FrameContext& frame) override;

 private:
  void leaveOutDarkCameras(SilhouetteSet& set);

  int threshold_ = 0;
  int min_cameras_ = 1;
  double dark_fraction_ = 0.05;
  std::vector<bool> dark_;
  std::vector<std::string> names_;  // per camera, for logging when a camera goes dark and comes back
};

}  // namespace voxcap

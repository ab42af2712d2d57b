#pragma once
// Stage `silhouette.load`: the dataset's silhouette masks as a silhouette set (frame set ->
// silhouette set). A camera without a readable mask for the frame is left out; too few cameras fail
// the frame. A camera gone dark is left out too (camera_gate.h).

#include "voxcap/pipeline/stage.h"
#include "voxcap/silhouette/camera_gate.h"

namespace voxcap {

class SilhouetteLoadStage : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::FrameSet; }
  PayloadType outputType() const override { return PayloadType::SilhouetteSet; }

 protected:
  void declareOptions(Options& options) override;
  void checkOptions() const override;
  void prepare(const StageContext& context) override;
  void prefetchInput(const FrameSet& frames) const override;
  Payload run(const Payload& input, FrameContext& frame) override;

 private:
  int threshold_ = 0;
  CameraGate cameras_;  // min_cameras, dark_fraction
};

}  // namespace voxcap

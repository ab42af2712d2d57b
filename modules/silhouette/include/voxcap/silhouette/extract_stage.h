#pragma once
// Stage `silhouette.extract`: silhouettes from the dataset's colour frames (frame set -> silhouette
// set), for recordings that come without masks. Background per camera: the dataset's
// background.png, else one estimated from the capture (background_estimate.h; needs the rig's
// volume; the pixels it leaves undecided decided by each frame's colours, colour_decision.h), else
// the per-pixel median of frames spread over the sequence. A camera without a
// colour frame for a frame is left out of that frame (and said so); a dark camera is left out as
// in `silhouette.load` (camera_gate.h). With `dump: true` the backgrounds used (and an estimate's
// undecided pixels) are written to the dump folder.

#include <string>
#include <vector>

#include "voxcap/pipeline/stage.h"
#include "voxcap/silhouette/camera_gate.h"
#include "voxcap/silhouette/extractor.h"
#include "voxcap/silhouette/view_consistency.h"

namespace voxcap {

class SilhouetteExtractStage : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::FrameSet; }
  PayloadType outputType() const override { return PayloadType::SilhouetteSet; }

 protected:
  void declareOptions(Options& options) override;
  void checkOptions() const override;
  void checkContext(const StageContext& context) const override;
  void prepare(const StageContext& context) override;
  void prefetchInput(const FrameSet& frames) const override;
  Payload run(const Payload& input, FrameContext& frame) override;

 private:
  ExtractorOptions extractorOptions() const;
  ViewConsistencyOptions consistencyOptions() const;
  // Every camera's background (and undecided pixels) as the `background` option says, and
  // whether it is the camera's background.png (`plates`).
  void prepareBackgrounds(const StageContext& context, std::vector<cv::Mat>& backgrounds,
                          std::vector<bool>& plates);
  // Whether the background is estimated from the frames: `estimate`, or `auto` with the static
  // model, a capture volume and a camera without background.png.
  bool estimatesBackground(const StageContext& context) const;

  std::string method_ = "static";
  std::string background_ = "auto";
  int median_frames_ = 25;
  int median_stride_ = 10;
  int estimate_frames_ = 25;
  double estimate_cell_ = 0.04;
  bool undecided_colour_ = true;
  double threshold_ = 30.0;
  double weak_threshold_ = 10.0;
  bool shadows_ = true;
  double shadow_min_ = 0.35, shadow_max_ = 0.92, shadow_chroma_ = 0.035;
  bool shadow_texture_ = true;
  int shadow_window_ = 3;
  double shadow_ncc_ = 0.5, shadow_significance_ = 3.0, shadow_contrast_ = 5.0;
  bool chroma_half_ = false;
  int open_px_ = 1, close_px_ = 1, max_components_ = 1;
  double min_component_fraction_ = 0.1, max_hole_fraction_ = 0.001;
  int history_ = 300;
  double background_rate_ = 0.0;
  bool consistency_ = false;
  bool close_first_ = false;
  bool consistency_floor_shadows_ = false;
  bool consistency_components_ = false;
  // Per camera: its smaller components are decided by the other views (consistency_components,
  // on the cameras with a plate).
  std::vector<bool> decide_components_;
  double consistency_step_ = 0.03, consistency_floor_ = 0.1;
  Rig rig_;
  Box3d volume_;

  std::vector<SilhouetteExtractor> extractors_;  // per camera
  std::vector<cv::Mat> undecided_;  // per camera: an estimate's undecided pixels, added to the mask
  std::vector<std::string> names_;
  CameraGate cameras_;  // min_cameras, dark_fraction
};

}  // namespace voxcap

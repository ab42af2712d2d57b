#pragma once
// Stage `init.silhouette` (labelled cloud -> pose): the paper's automatic initialisation (Sec. 3).
// By default it initialises once, on the first frame where the subject is well separated, trying
// the following frames until one succeeds (Step 6) and logging which frame and why others failed;
// after that it gives an empty pose that the tracker ignores. With `every_frame: true` it
// initialises on every frame: the no-tracking baseline of the benchmarks.
// With `fit_from: <joints.csv>` (a diagnostic) the body fit starts from that file's pose of each
// frame instead of the initialiser's, with its bone lengths: given the capture's truth, what the
// fit alone reaches, the floor under the initial-pose error (scripts/bench_init.sh). The
// initialiser still decides which frames are usable; only the fitted pose's standing check
// (standingPoseProblem) can then judge a frame otherwise.

#include <map>
#include <memory>
#include <string>

#include "voxcap/init/initializer.h"
#include "voxcap/pipeline/stage.h"

namespace voxcap {

class InitStage : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::Cloud; }
  PayloadType outputType() const override { return PayloadType::Pose; }

 protected:
  void declareOptions(Options& options) override;
  void checkOptions() const override;
  void prepare(const StageContext& context) override;
  Payload run(const Payload& input, FrameContext& frame) override;

  std::string saveState() const override;
  void restoreState(const std::string& state) override;

 private:
  // The payload of a successful initialisation on `frame` (and no more tries after it).
  PosePayload initialised(int frame, const Skeleton& pose, const BodyModel& model);
  // The payload of a frame the initialisation could not use, for `reason`: logged and counted; after
  // template_after such frames the standing template is tried; after max_tries, an error.
  PosePayload refused(const CloudPayload& cloud, const SilhouetteSet& silhouettes, const std::string& reason);

  // The fit's start on `frame` from fit_from's poses; false (and `reason`) when the file has none.
  bool startFromFile(int frame, Skeleton& pose, BodyModel& model, std::string& reason) const;

  double torso_threshold_ = 0.5;
  std::string fit_from_;
  std::map<int, Skeleton> fit_from_poses_;
  bool every_frame_ = false, fit_body_ = true;
  int max_tries_ = 120, template_after_ = 30;
  StageContext context_;
  Box3d volume_;  // the carved volume, for the body fit
  std::unique_ptr<Initializer> initializer_;
  double voxel_size_ = 0;
  bool done_ = false;
  int tries_ = 0;
};

}  // namespace voxcap

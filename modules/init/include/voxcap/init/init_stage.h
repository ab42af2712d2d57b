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

#include "voxcap/init/init_attempt.h"
#include "voxcap/pipeline/stage.h"

namespace voxcap {

class InitStage : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::Cloud; }
  PayloadType outputType() const override { return PayloadType::Pose; }
  std::vector<PayloadType> reads() const override { return {PayloadType::SilhouetteSet}; }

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
  // The payload of a frame the initialisation could not use, for `refusal`: logged and counted;
  // after template_after such frames the standing template is tried; after max_tries, an error.
  PosePayload refused(const CloudPayload& cloud, const SilhouetteSet& silhouettes,
                      const Refusal& refusal);
  // With dump: true, the frame's detected extremities as <frame>_extremities.csv.
  void dumpDetection(const BodyDetection& detection, int frame) const;

  InitAttemptOptions attempt_options_;
  std::string fit_from_;
  std::map<int, Skeleton> fit_from_poses_;
  bool every_frame_ = false;
  std::string start_;  // paper | detection (parseInitStart)
  InitStart start_kind_ = InitStart::Paper;
  int max_tries_ = 0, template_after_ = 0;
  std::unique_ptr<InitAttempt> attempt_;
  bool done_ = false;
  int tries_ = 0;
};

}  // namespace voxcap

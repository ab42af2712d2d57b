#pragma once
// One attempt at (re)initialising on a frame, the flow init.silhouette and track.hierarchical
// share: the paper's initialisation (Sec. 3, Initializer), the pose fitted to the frame's voxels
// (ours, body_fit.h), then the refusal checks (init_checks.h); or the pose from the detected
// extremities (detection_init.h); or, where a stage's policy asks for it, the standing template
// (template_init.h). Which frames to try, and when to fall back on the
// template, stays with each stage.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "voxcap/init/detection_init.h"
#include "voxcap/init/init_checks.h"
#include "voxcap/init/initializer.h"
#include "voxcap/pipeline/stage.h"

namespace voxcap {

// How an attempt finds its pose: the paper's Sec. 3 (InitAttempt::paper) or the extremities
// detected in the voxels (InitAttempt::fromDetection). Stage options spell it paper | detection.
enum class InitStart { Paper, Detection };
// "paper" or "detection"; throws voxcap::Error naming the valid values.
InitStart parseInitStart(const std::string& text);

struct InitAttemptOptions {
  double torso_threshold =
      Skeleton2dOptions{}.torso_threshold;  // the paper's Step 1 (skeleton2d.h)
  bool fit_body = true;                     // fit the paper's pose to the voxels, then check it
  int headings = DetectionInitOptions{}.headings;  // the detection start's facings tried
  InitCheckLimits limits;
};

// The subject an earlier initialisation found: a re-initialisation keeps its bone lengths and body
// model, taking only the new pose's directions.
struct KnownSubject {
  Skeleton lengths;
  BodyModel model;
};

// Where the body fit starts instead of the paper's pose (init.silhouette's fit_from): `pose` null
// or incomplete refuses the frame (InitCheck::StartPose).
struct FitStart {
  const Skeleton* pose = nullptr;
  std::string source;  // the file, for the refusal's text
};

struct InitOutcome {
  Refusal refusal;  // InitCheck::None when the pose may be used
  bool ok() const { return !refusal; }
  Skeleton pose;
  BodyModel model;
  bool from_template = false;
  bool from_detection = false;
  std::string note;         // the template's facing, when from_template
  BodyDetection detection;  // the extremities the pose was built from, when from_detection
  InitResult
      paper;  // the paper's steps as run (for dumps and the chosen view); empty for a template
};

class InitAttempt {
 public:
  InitAttempt(const StageContext& context, const InitAttemptOptions& options);

  // The paper's initialisation on the frame, fitted and checked. `rays`: the frame's silhouette
  // rays (silhouette_rays.h), computed here when null. `subject`: kept lengths (no lengths
  // measured); null for a first initialisation, which measures the arms and torso from the voxels.
  InitOutcome paper(const CloudPayload& cloud, const SilhouetteSet& silhouettes,
                    const std::vector<Ray>* rays = nullptr, const KnownSubject* subject = nullptr,
                    const FitStart* start = nullptr);
  // The pose from the extremities detected in the frame's voxels, in any pose (detection_init.h),
  // then the fitted-pose checks; with a known subject, its lengths kept and the pose fitted again
  // at them.
  InitOutcome fromDetection(const CloudPayload& cloud, const SilhouetteSet& silhouettes,
                            const std::vector<Ray>* rays = nullptr,
                            const KnownSubject* subject = nullptr);
  // paper() or fromDetection(), as `how` says; `start` is the paper's only.
  InitOutcome attempt(InitStart how, const CloudPayload& cloud, const SilhouetteSet& silhouettes,
                      const std::vector<Ray>* rays = nullptr, const KnownSubject* subject = nullptr,
                      const FitStart* start = nullptr);
  // The standing template on the frame's voxels; with a known subject, its lengths kept and the
  // pose fitted again at them.
  InitOutcome standingTemplate(const CloudPayload& cloud, const SilhouetteSet& silhouettes,
                               const std::vector<Ray>* rays = nullptr,
                               const KnownSubject* subject = nullptr);

  const InitAttemptOptions& options() const { return options_; }
  const Box3d& volume() const { return volume_; }
  const StageContext& context() const { return context_; }

 private:
  const Initializer& initializer(const VoxelGrid& grid);
  // `given` when there is one, else the frame's rays computed into `own`.
  const std::vector<Ray>* raysOf(const SilhouetteSet& silhouettes, const std::vector<Ray>* given,
                                 std::vector<Ray>& own) const;
  // `out`'s pose given the known subject's bone lengths and model, fitted to the voxels again.
  void refitAs(const KnownSubject& subject, const CloudPayload& cloud, const std::vector<Ray>& rays,
               InitOutcome& out) const;

  StageContext context_;
  InitAttemptOptions options_;
  Box3d volume_;  // the carved volume: its floor holds the fitted legs up
  std::unique_ptr<Initializer> initializer_;
  VoxelGrid grid_;  // the grid initializer_ carves on
};

}  // namespace voxcap

#pragma once
// The checks an initial pose must pass before tracking starts from it (ours, after paper Sec. 3,
// Step 6: a frame the initialisation cannot use is refused and the next one tried). Each check has
// a name, a typed result and its threshold in InitCheckLimits, which init.silhouette and
// track.hierarchical both expose as options (declareInitCheckOptions). The measurements behind each
// default are in docs/method.md ("Refusal checks").

#include <optional>
#include <string>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/camera.h"
#include "voxcap/core/voxel_grid.h"

namespace voxcap {

class Options;
struct BodyFitOptions;

// Why an attempt at (re)initialisation was refused.
enum class InitCheck {
  None,        // not refused
  PaperSteps,  // one of the paper's steps failed (Initializer: no usable view, no junction, ...)
  StartPose,   // fit_from gives no complete pose for the frame
  Upright,     // head, neck and pelvis not stacked upright
  KneeAbovePelvis,  // a knee above the pelvis
  FootOnFloor,      // no foot near the floor
  KneesApart,       // the two knees coincide
  ShinsDown,        // a shin far from straight down
  KneesForward,     // the knees bend backwards: the pose faces the wrong way
  LegsSides,        // the legs fit the voxels clearly better the other way round
  Template,         // the standing template did not fit either
  Detection,        // no whole body detected in the volume, or no hypothesis fitted it
};
// The check's name as options and logs spell it ("knees_forward").
const char* initCheckName(InitCheck check);

struct Refusal {
  InitCheck check = InitCheck::None;
  std::string detail;  // what was measured, for the log
  explicit operator bool() const { return check != InitCheck::None; }
  std::string text() const;  // "<name>: <detail>"
};

// Thresholds of the checks, fractions of the subject's height H unless said otherwise.
struct InitCheckLimits {
  double min_neck_above_pelvis = 0.15;  // Upright
  double max_knee_above_pelvis = 0.05;  // KneeAbovePelvis
  double max_lowest_ankle = 0.2;        // FootOnFloor: the lower ankle's height
  double min_knee_spacing = 0.05;       // KneesApart: about a knee's breadth
  double min_shin_down_cos = 0.5;       // ShinsDown: cosine of the shin's angle to straight down
  double max_knees_back = 0.05;  // KneesForward: the more forward knee behind its hip-ankle line
  double min_legs_swapped_cost = 0.95;  // LegsSides: the swapped legs' fit cost over the pose's own
};

// Declares the limits as options of a stage, with help text: one declaration for both stages.
void declareInitCheckOptions(Options& options, InitCheckLimits& limits);
// The first option whose value is out of range, and what is wrong with it; none when all are fine.
struct OptionProblem {
  std::string option, problem;
};
std::optional<OptionProblem> initCheckLimitsProblem(const InitCheckLimits& limits);

// The standing checks (Upright ... ShinsDown), in that order, on `pose` of a subject `height` tall:
// what the paper's initialisation needs of a frame.
Refusal standingPoseRefusal(const Skeleton& pose, double height,
                            const InitCheckLimits& limits = {});
// How far the more forward knee lies ahead of its hip-ankle line, along the pose's own forward
// (torsoForward, level), metres. A knee bends forwards; straight, it lies on that line.
double kneesAhead(const Skeleton& pose);
// For a pose fitted to the voxels (body_fit.h): the standing checks, then KneesForward.
Refusal fittedPoseRefusal(const Skeleton& pose, double height, const InitCheckLimits& limits = {});
// LegsSides: `pose` refitted with its knees and ankles exchanged (legsSwappedCostRatio,
// body_fit.h).
Refusal legsSidesRefusal(const LabelledCloud& cloud, const VoxelGrid& grid, const Skeleton& pose,
                         const BodyModel& model, const BodyFitOptions& options,
                         const std::vector<Ray>& rays, const InitCheckLimits& limits = {});

}  // namespace voxcap

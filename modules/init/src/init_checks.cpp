#include "voxcap/init/init_checks.h"

#include <cmath>
#include <tuple>

#include "voxcap/init/body_fit.h"
#include "voxcap/pipeline/options.h"

namespace voxcap {
namespace {

// `x` times 100, rounded: metres as centimetres, a fraction as a percentage.
std::string hundredths(double x) { return std::to_string(static_cast<int>(std::lround(100 * x))); }

}  // namespace

const char* initCheckName(InitCheck check) {
  switch (check) {
    case InitCheck::None:
      return "none";
    case InitCheck::PaperSteps:
      return "paper_steps";
    case InitCheck::StartPose:
      return "start_pose";
    case InitCheck::Upright:
      return "upright";
    case InitCheck::KneeAbovePelvis:
      return "knee_above_pelvis";
    case InitCheck::FootOnFloor:
      return "foot_on_floor";
    case InitCheck::KneesApart:
      return "knees_apart";
    case InitCheck::ShinsDown:
      return "shins_down";
    case InitCheck::KneesForward:
      return "knees_forward";
    case InitCheck::LegsSides:
      return "legs_sides";
    case InitCheck::Template:
      return "template";
    case InitCheck::Detection:
      return "detection";
  }
  return "?";
}

std::string Refusal::text() const { return std::string(initCheckName(check)) + ": " + detail; }

void declareInitCheckOptions(Options& o, InitCheckLimits& l) {
  const InitCheckLimits d;
  o.add("check_neck_above_pelvis",
        "refuse an initial pose whose neck is under this fraction of the height above the pelvis "
        "(or whose head is not above the neck)",
        &l.min_neck_above_pelvis, d.min_neck_above_pelvis);
  o.add("check_knee_above_pelvis",
        "refuse an initial pose with a knee more than this fraction of the height above the pelvis",
        &l.max_knee_above_pelvis, d.max_knee_above_pelvis);
  o.add("check_lowest_ankle",
        "refuse an initial pose whose lower ankle is higher than this fraction of the height (no "
        "foot near the floor)",
        &l.max_lowest_ankle, d.max_lowest_ankle);
  o.add("check_knee_spacing",
        "refuse an initial pose whose knees are closer than this fraction of the height (one thigh "
        "took in the other knee)",
        &l.min_knee_spacing, d.min_knee_spacing);
  o.add("check_shin_down_cos",
        "refuse an initial pose with a shin whose angle to straight down has a cosine under this",
        &l.min_shin_down_cos, d.min_shin_down_cos);
  o.add("check_knees_back",
        "refuse a fitted initial pose whose more forward knee lies more than this fraction of the "
        "height behind its hip-ankle line (it faces the wrong way)",
        &l.max_knees_back, d.max_knees_back);
  o.add("check_legs_swapped_cost",
        "refuse a fitted initial pose whose legs, knees and ankles exchanged and refitted, cost "
        "under this fraction of its own (its sides are not known)",
        &l.min_legs_swapped_cost, d.min_legs_swapped_cost);
}

std::optional<OptionProblem> initCheckLimitsProblem(const InitCheckLimits& l) {
  struct Range {
    const char* option;
    double value, lo, hi;
    const char* text;
  };
  const Range ranges[] = {
      {"check_neck_above_pelvis", l.min_neck_above_pelvis, 0, 1, "in [0, 1]"},
      {"check_knee_above_pelvis", l.max_knee_above_pelvis, -1, 1, "in [-1, 1]"},
      {"check_lowest_ankle", l.max_lowest_ankle, 0, 1, "in [0, 1]"},
      {"check_knee_spacing", l.min_knee_spacing, 0, 1, "in [0, 1]"},
      {"check_shin_down_cos", l.min_shin_down_cos, 0, 1, "in [0, 1]"},
      {"check_knees_back", l.max_knees_back, -1, 1, "in [-1, 1]"},
      {"check_legs_swapped_cost", l.min_legs_swapped_cost, 0, 1e300, "0 or more"},
  };
  for (const Range& r : ranges)
    if (!(r.value >= r.lo && r.value <= r.hi))
      return OptionProblem{r.option,
                           std::string("must be ") + r.text + ", got " + std::to_string(r.value)};
  return std::nullopt;
}

Refusal standingPoseRefusal(const Skeleton& s, double H, const InitCheckLimits& l) {
  if (!(s[Joint::Head].z() > s[Joint::Neck].z() &&
        s[Joint::Neck].z() > s[Joint::Pelvis].z() + l.min_neck_above_pelvis * H))
    return {InitCheck::Upright, "head, neck and pelvis are not stacked upright"};
  if (std::max(s[Joint::LKnee].z(), s[Joint::RKnee].z()) >
      s[Joint::Pelvis].z() + l.max_knee_above_pelvis * H)
    return {InitCheck::KneeAbovePelvis, "a knee above the pelvis"};
  if (std::min(s[Joint::LAnkle].z(), s[Joint::RAnkle].z()) > l.max_lowest_ankle * H)
    return {InitCheck::FootOnFloor, "no foot near the floor"};
  if ((s[Joint::LKnee] - s[Joint::RKnee]).norm() < l.min_knee_spacing * H)
    return {InitCheck::KneesApart, "the two knees coincide"};
  for (const auto& [knee, ankle] :
       {std::make_pair(Joint::LKnee, Joint::LAnkle), std::make_pair(Joint::RKnee, Joint::RAnkle)}) {
    // A shin far from straight down: the lower leg's voxels took in the other leg's or the visual
    // hull's phantom volume between the feet.
    const Eigen::Vector3d shin = s[ankle] - s[knee];
    if (shin.z() > -l.min_shin_down_cos * shin.norm())
      return {InitCheck::ShinsDown,
              std::string("the ") + jointName(ankle) + " is not below its knee"};
  }
  return {};
}

double kneesAhead(const Skeleton& s) {
  Eigen::Vector3d forward = torsoForward(s);
  forward.z() = 0;
  forward.normalize();
  double ahead = -1e9;
  for (const auto& [hip, knee, ankle] :
       {std::make_tuple(Joint::LHip, Joint::LKnee, Joint::LAnkle),
        std::make_tuple(Joint::RHip, Joint::RKnee, Joint::RAnkle)}) {
    const Eigen::Vector3d chord = (s[ankle] - s[hip]).normalized();
    const Eigen::Vector3d off = s[knee] - s[hip] - (s[knee] - s[hip]).dot(chord) * chord;
    ahead = std::max(ahead, off.dot(forward));
  }
  return ahead;
}

Refusal fittedPoseRefusal(const Skeleton& s, double H, const InitCheckLimits& l) {
  if (Refusal r = standingPoseRefusal(s, H, l)) return r;
  if (const double ahead = kneesAhead(s); ahead < -l.max_knees_back * H)
    return {InitCheck::KneesForward,
            "the knees bend backwards (" + hundredths(-ahead) +
                " cm behind the hip-ankle line): the pose faces the wrong way"};
  return {};
}

Refusal legsSidesRefusal(const LabelledCloud& cloud, const VoxelGrid& grid, const Skeleton& pose,
                         const BodyModel& model, const BodyFitOptions& options,
                         const std::vector<Ray>& rays, const InitCheckLimits& l) {
  const double ratio = legsSwappedCostRatio(cloud, grid, pose, model, options, rays);
  if (ratio >= l.min_legs_swapped_cost) return {};
  return {InitCheck::LegsSides, "its legs fit the voxels " + hundredths(1 - ratio) +
                                    "% better the other way round: which leg is left is not known"};
}

}  // namespace voxcap

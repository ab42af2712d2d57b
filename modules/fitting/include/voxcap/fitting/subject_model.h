#pragma once
// The subject's bone lengths and limb radii fitted over time (ours, beyond the paper's one-frame
// model of Sec. 3): one frame shows little of where a knee or elbow lies along its limb, many
// frames of a moving subject show it. For every observed frame and every body dimension (a bone
// length or a part's radius, left and right together) the articulated fit's cost
// (articulated_fit.h) is measured with the dimension a step shorter and a step longer, each time
// refitting the tracked pose briefly. A parabola through the three costs gives that frame's
// curvature and minimum; the estimate is the curvature-weighted mean of the frames' minima, so
// frames that tell a dimension well count most and frames that do not tell it (a concave or flat
// profile) not at all. No threshold decides which dimension to believe: one cost scores every
// candidate.

#include <array>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/state_codec.h"
#include "voxcap/fitting/articulated_fit.h"

namespace voxcap {

// The body dimensions fitted: eight bone lengths and six radii, left and right sides shared.
enum class SubjectDimension : int {
  Spine = 0,  // pelvis to neck
  NeckToHead,
  Shoulder,  // neck to each shoulder
  Hip,       // pelvis to each hip
  UpperArm,
  Forearm,
  Thigh,
  Shin,
  HeadRadius,
  TorsoRadius,
  UpperArmRadius,
  ForearmRadius,
  ThighRadius,
  ShinRadius,
};
constexpr int kNumSubjectDimensions = 14;
const char* subjectDimensionName(SubjectDimension d);

struct SubjectModelOptions {
  // Frames observed before the model is first changed: the estimate of a few frames is noisy.
  int warmup = 6;
  // Frames the estimate remembers: each frame's weight fades by 1 - 1/memory per frame observed
  // after it, since its minima were measured about older values of the other dimensions.
  double memory = 8.0;
  // The start's value (the initialisation's) weighs as this many frames of the mean curvature
  // observed, against the frames' minima: 0, the frames alone decide. The cylinder model's optimum
  // is not the subject's joints (docs/method.md), so a start that is right is kept nearer.
  double prior_frames = 0.0;
  // The probe either side of a dimension's current value, metres.
  double length_step = 0.02, radius_step = 0.01;
  // A frame's parabola minimum is taken at most this many probe steps from the current value (the
  // parabola is only a local model of the cost).
  double max_steps = 2.0;
  // A dimension stays within this fraction of its value at the start (the initialisation's).
  double max_change = 0.3;
  // The refit of each probe (articulated_fit.h): iterations and voxels.
  int iterations = 2;
  int max_voxels = 600;
};

class SubjectModel {
 public:
  explicit SubjectModel(const SubjectModelOptions& options = {}) : options_(options) {}

  // Starts again from `model` and the bone lengths of `pose` (a new subject).
  void reset(const BodyModel& model, const Skeleton& pose);
  bool started() const { return started_; }
  int observed() const { return observed_; }

  // Observes one tracked frame: `voxels` (non-interior) and `field` as the articulated fit takes
  // them, `fit` its options, `rays` the silhouette rays. After the warm-up, sets `model` and
  // `pose` to the current estimate (the pose's bones keep their directions) and returns true.
  bool observe(const std::vector<Eigen::Vector3f>& voxels, const DistanceField& field,
               const ArticulatedFitOptions& fit, const std::vector<Ray>& rays, Skeleton& pose,
               BodyModel& model);

  // The current estimate of one dimension (metres).
  double value(SubjectDimension d) const { return value_[static_cast<int>(d)]; }

  void save(StateWriter& out) const;
  void restore(StateReader& in);

 private:
  SubjectModelOptions options_;
  bool started_ = false;
  int observed_ = 0;
  std::array<double, kNumSubjectDimensions> value_{}, initial_{};
  // Sums over the observed frames of each dimension's parabola curvature, and of the curvature
  // times the parabola's minimum.
  std::array<double, kNumSubjectDimensions> curvature_sum_{}, weighted_minimum_sum_{};
  std::array<double, kNumSubjectDimensions> curvature_total_{};  // unfaded
};

// `model` and `pose` with dimension `d` set to `value` (both sides; lengths keep the bones'
// directions).
void setSubjectDimension(SubjectDimension d, double value, Skeleton& pose, BodyModel& model);
// Dimension `d` of `model` and `pose` (the mean of both sides).
double subjectDimension(SubjectDimension d, const Skeleton& pose, const BodyModel& model);

}  // namespace voxcap

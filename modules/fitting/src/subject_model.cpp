#include "voxcap/fitting/subject_model.h"

#include <algorithm>
#include <cmath>

#include "voxcap/core/parallel.h"

namespace voxcap {
namespace {

struct DimensionSpec {
  const char* name;
  bool radius;        // a part's radius, else a bone length
  Joint bones[2];     // the bones' distal joints (lengths), both sides
  BodyPart parts[2];  // the parts (radii), both sides
  int sides;
};

const DimensionSpec kSpecs[kNumSubjectDimensions] = {
    {"spine", false, {Joint::Neck, Joint::Neck}, {}, 1},
    {"neck_to_head", false, {Joint::Head, Joint::Head}, {}, 1},
    {"shoulder", false, {Joint::LShoulder, Joint::RShoulder}, {}, 2},
    {"hip", false, {Joint::LHip, Joint::RHip}, {}, 2},
    {"upper_arm", false, {Joint::LElbow, Joint::RElbow}, {}, 2},
    {"forearm", false, {Joint::LWrist, Joint::RWrist}, {}, 2},
    {"thigh", false, {Joint::LKnee, Joint::RKnee}, {}, 2},
    {"shin", false, {Joint::LAnkle, Joint::RAnkle}, {}, 2},
    {"head_radius", true, {}, {BodyPart::Head, BodyPart::Head}, 1},
    {"torso_radius", true, {}, {BodyPart::Torso, BodyPart::Torso}, 1},
    {"upper_arm_radius", true, {}, {BodyPart::LUpperArm, BodyPart::RUpperArm}, 2},
    {"forearm_radius", true, {}, {BodyPart::LLowerArm, BodyPart::RLowerArm}, 2},
    {"thigh_radius", true, {}, {BodyPart::LUpperLeg, BodyPart::RUpperLeg}, 2},
    {"shin_radius", true, {}, {BodyPart::LLowerLeg, BodyPart::RLowerLeg}, 2},
};

const DimensionSpec& spec(SubjectDimension d) { return kSpecs[static_cast<int>(d)]; }

}  // namespace

const char* subjectDimensionName(SubjectDimension d) { return spec(d).name; }

double subjectDimension(SubjectDimension d, const Skeleton& pose, const BodyModel& model) {
  const DimensionSpec& s = spec(d);
  double sum = 0;
  for (int k = 0; k < s.sides; ++k)
    sum += s.radius ? model.cylinder(s.parts[k]).radius : pose.boneLength(s.bones[k]);
  return sum / s.sides;
}

void setSubjectDimension(SubjectDimension d, double value, Skeleton& pose, BodyModel& model) {
  const DimensionSpec& s = spec(d);
  if (s.radius) {
    for (int k = 0; k < s.sides; ++k) model.cylinder(s.parts[k]).radius = value;
    return;
  }
  BoneLengths lengths = boneLengths(pose);
  for (int k = 0; k < s.sides; ++k) lengths[idx(s.bones[k])] = value;
  pose = withBoneLengths(pose, lengths);
  model.updateLengths(pose);
}

void SubjectModel::reset(const BodyModel& model, const Skeleton& pose) {
  for (int i = 0; i < kNumSubjectDimensions; ++i)
    value_[i] = initial_[i] = subjectDimension(static_cast<SubjectDimension>(i), pose, model);
  curvature_sum_.fill(0);
  weighted_minimum_sum_.fill(0);
  curvature_total_.fill(0);
  observed_ = 0;
  started_ = true;
}

bool SubjectModel::observe(const std::vector<Eigen::Vector3f>& voxels, const DistanceField& field,
                           const ArticulatedFitOptions& fit, const std::vector<Ray>& rays,
                           Skeleton& pose, BodyModel& model) {
  if (!started_) reset(model, pose);
  ArticulatedFitOptions o = fit;
  o.iterations = options_.iterations;
  o.max_voxels = options_.max_voxels;
  auto step = [&](SubjectDimension d) {
    return spec(d).radius ? options_.radius_step : options_.length_step;
  };
  // The cost of `model` at `start` after a brief refit.
  auto cost = [&](Skeleton start, const BodyModel& m) {
    const ArticulatedFit f = fitArticulated(voxels, field, m, start, o, rays);
    return f.cost_after;
  };
  // The centre and both probes of every dimension, each an independent refit.
  std::array<double, 2 * kNumSubjectDimensions> probe{};
  double centre = 0;
  parallelFor(2 * kNumSubjectDimensions + 1, [&](int k) {
    if (k == 2 * kNumSubjectDimensions) {
      centre = cost(pose, model);
      return;
    }
    const auto d = static_cast<SubjectDimension>(k / 2);
    Skeleton p = pose;
    BodyModel m = model;
    setSubjectDimension(d, subjectDimension(d, pose, model) + (k % 2 ? 1 : -1) * step(d), p, m);
    probe[k] = cost(p, m);
  });
  // Older frames' minima were measured about older values of the other dimensions: they fade.
  const double keep = 1.0 - 1.0 / options_.memory;
  for (int i = 0; i < kNumSubjectDimensions; ++i) {
    curvature_sum_[i] *= keep;
    weighted_minimum_sum_[i] *= keep;
  }
  for (int i = 0; i < kNumSubjectDimensions; ++i) {
    const auto d = static_cast<SubjectDimension>(i);
    const double h = step(d), v = subjectDimension(d, pose, model);
    const double c0 = probe[2 * i], c1 = probe[2 * i + 1];
    // The parabola through (v - h, c0), (v, centre), (v + h, c1).
    const double curvature = (c0 + c1 - 2 * centre) / (h * h);
    if (!(curvature > 0) || !std::isfinite(curvature)) continue;  // no minimum near: no say
    const double offset = std::clamp((c0 - c1) / (2 * h * curvature), -options_.max_steps * h,
                                     options_.max_steps * h);
    curvature_sum_[i] += curvature;
    weighted_minimum_sum_[i] += curvature * (v + offset);
    curvature_total_[i] += curvature;
  }
  ++observed_;
  if (observed_ < options_.warmup) return false;
  for (int i = 0; i < kNumSubjectDimensions; ++i) {
    if (!(curvature_sum_[i] > 0)) continue;
    const double lo = initial_[i] * (1 - options_.max_change),
                 hi = initial_[i] * (1 + options_.max_change);
    // The start's value as `prior_frames` frames of the mean curvature seen so far.
    const double prior = options_.prior_frames * curvature_total_[i] / observed_;
    value_[i] = std::clamp(
        (weighted_minimum_sum_[i] + prior * initial_[i]) / (curvature_sum_[i] + prior), lo, hi);
    setSubjectDimension(static_cast<SubjectDimension>(i), value_[i], pose, model);
  }
  return true;
}

void SubjectModel::save(StateWriter& out) const {
  out.flag(started_).integer(observed_);
  for (int i = 0; i < kNumSubjectDimensions; ++i)
    out.real(value_[i])
        .real(initial_[i])
        .real(curvature_sum_[i])
        .real(weighted_minimum_sum_[i])
        .real(curvature_total_[i]);
}

void SubjectModel::restore(StateReader& in) {
  started_ = in.flag();
  observed_ = static_cast<int>(in.integer());
  for (int i = 0; i < kNumSubjectDimensions; ++i) {
    value_[i] = in.real();
    initial_[i] = in.real();
    curvature_sum_[i] = in.real();
    weighted_minimum_sum_[i] = in.real();
    curvature_total_[i] = in.real();
  }
}

}  // namespace voxcap

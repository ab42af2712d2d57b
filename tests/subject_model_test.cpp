// The subject model fitted over time (fitting/subject_model.h): its dimensions, and the bone
// lengths it converges to on a tracked clip.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "carved_body.h"
#include "scene.h"
#include "voxcap/fitting/distance_field.h"
#include "voxcap/fitting/subject_model.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/synth/rig_presets.h"
#include "voxcap/tracking/tracker.h"

using namespace voxcap;

TEST_CASE("a subject dimension sets both sides and keeps the bones' directions", "[subject]") {
  const Skeleton pose = builtinMotion("walk", 10, 60).frames[5];
  Skeleton p = pose;
  BodyModel model = BodyModel::fromSkeleton(pose);
  setSubjectDimension(SubjectDimension::Thigh, 0.5, p, model);
  CHECK(p.boneLength(Joint::LKnee) == Approx(0.5));
  CHECK(p.boneLength(Joint::RKnee) == Approx(0.5));
  CHECK(model.cylinder(BodyPart::LUpperLeg).length == Approx(0.5));
  // The hips stay, the thigh's direction is kept, and the shin moves with the knee.
  CHECK((p[Joint::LHip] - pose[Joint::LHip]).norm() < 1e-12);
  CHECK((p[Joint::LKnee] - p[Joint::LHip])
            .normalized()
            .dot((pose[Joint::LKnee] - pose[Joint::LHip]).normalized()) == Approx(1.0));
  CHECK(p.boneLength(Joint::LAnkle) == Approx(pose.boneLength(Joint::LAnkle)));
  CHECK(subjectDimension(SubjectDimension::Thigh, p, model) == Approx(0.5));

  setSubjectDimension(SubjectDimension::TorsoRadius, 0.2, p, model);
  CHECK(model.cylinder(BodyPart::Torso).radius == 0.2);
  CHECK(p.boneLength(Joint::LKnee) == Approx(0.5));
}

TEST_CASE("the subject model's dimensions fit later frames better than the start's",
          "[subject][track_sequence]") {
  // The tracker started from the generator's first pose with every bone group's length off by
  // 8-15% (as an initialisation from prior proportions is) tracks 100 frames of a walk, fitting
  // the subject's dimensions as it goes. On the 50 frames after them, refitted from the true
  // pose, the dimensions it found leave a lower articulated-fit cost than the start's.
  const Motion motion = builtinMotion("walk", 150, 60);
  const Skeleton& truth = motion.frames[0];
  BoneLengths wrong = boneLengths(truth);
  const std::pair<Joint, double> scale[] = {
      {Joint::Neck, 1.10},      {Joint::Head, 0.88},   {Joint::LShoulder, 0.90},
      {Joint::RShoulder, 0.90}, {Joint::LHip, 1.15},   {Joint::RHip, 1.15},
      {Joint::LElbow, 1.12},    {Joint::RElbow, 1.12}, {Joint::LWrist, 0.90},
      {Joint::RWrist, 0.90},    {Joint::LKnee, 0.92},  {Joint::RKnee, 0.92},
      {Joint::LAnkle, 1.08},    {Joint::RAnkle, 1.08}};
  for (const auto& [j, s] : scale) wrong[idx(j)] *= s;
  const Skeleton start = withBoneLengths(truth, wrong);
  const BodyModel start_model = BodyModel::fromSkeleton(start);

  const test::CarvedBody capture(rigPreset("he4"));
  TrackerOptions options;
  options.subject_every = 2;
  HierarchicalTracker tracker(options);
  tracker.reset(start, start_model);
  for (int f = 1; f < 100; ++f) {
    const LabelledCloud cloud = capture.carve(motion.frames[f]);
    REQUIRE(tracker.track(cloud, test::gridOf(cloud)).ok);
  }
  CHECK(tracker.subject().observed() >= 40);
  const BoneLengths fitted = boneLengths(tracker.pose());
  const BodyModel& fitted_model = tracker.model();

  double cost_start = 0, cost_fitted = 0;
  for (int f = 100; f < motion.frameCount(); f += 5) {
    const LabelledCloud cloud = capture.carve(motion.frames[f]);
    const FitVoxels voxels = fitVoxels(cloud);
    const DistanceField field(voxels.all, test::gridOf(cloud));
    ArticulatedFitOptions o;
    o.iterations = 6;
    auto cost = [&](const BoneLengths& lengths, const BodyModel& model) {
      Skeleton pose = withBoneLengths(motion.frames[f], lengths);
      const ArticulatedFit fit = fitArticulated(voxels.boundary, field, model, pose, o);
      return fit.cost_after;
    };
    cost_start += cost(wrong, start_model);
    cost_fitted += cost(fitted, fitted_model);
  }
  CAPTURE(cost_start, cost_fitted);
  CHECK(cost_fitted < 0.9 * cost_start);
}

TEST_CASE("the subject model's prior holds the start's dimensions", "[subject]") {
  // Voxels filling the model's own cylinders, the estimate started with every bone 10% long: with
  // no prior the dimensions move, with the start weighing as a million frames they stay.
  const Motion motion = builtinMotion("walk", 40, 60);
  const BodyModel truth = BodyModel::fromSkeleton(motion.frames[0]);
  BoneLengths start_lengths = boneLengths(motion.frames[0]);
  for (double& l : start_lengths) l *= 1.1;
  auto largestMove = [&](double prior_frames) {
    SubjectModelOptions o;
    o.prior_frames = prior_frames;
    SubjectModel subject(o);
    BoneLengths lengths = start_lengths;
    Skeleton pose = withBoneLengths(motion.frames[0], lengths);
    BodyModel model = BodyModel::fromSkeleton(pose);
    const Skeleton start = pose;
    const BodyModel start_model = model;
    for (int f = 0; f < motion.frameCount(); f += 2) {
      pose = withBoneLengths(motion.frames[f], lengths);
      const auto voxels = test::modelVoxels(truth, motion.frames[f]);
      subject.observe(voxels, DistanceField(voxels, test::gridOf(voxels)), ArticulatedFitOptions{},
                      {}, pose, model);
      lengths = boneLengths(pose);
    }
    double largest = 0;
    for (int i = 0; i < kNumSubjectDimensions; ++i) {
      const auto d = static_cast<SubjectDimension>(i);
      largest =
          std::max(largest, std::abs(subject.value(d) - subjectDimension(d, start, start_model)));
    }
    return largest;
  };
  CHECK(largestMove(0.0) > 0.01);
  CHECK(largestMove(1e6) < 0.001);
}

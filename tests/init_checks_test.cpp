#include <catch2/catch.hpp>

#include "builtin_stages.h"
#include "captured_log.h"
#include "carved_body.h"
#include "voxcap/core/error.h"
#include "voxcap/init/init_checks.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/synth/rig_presets.h"

using namespace voxcap;

namespace {

// One refusal check, and the option value that makes it refuse a frame the defaults accept.
struct Forced {
  InitCheck check;
  const char* option;
  const char* value;
};

const Forced kForced[] = {
    {InitCheck::Upright, "check_neck_above_pelvis",
     "1"},  // the neck a whole height above the pelvis
    {InitCheck::KneeAbovePelvis, "check_knee_above_pelvis", "-0.5"},
    {InitCheck::FootOnFloor, "check_lowest_ankle", "0"},
    {InitCheck::KneesApart, "check_knee_spacing", "1"},
    {InitCheck::ShinsDown, "check_shin_down_cos", "1"},
    {InitCheck::KneesForward, "check_knees_back", "-0.5"},  // every knee counts as behind its line
    {InitCheck::LegsSides, "check_legs_swapped_cost",
     "1000"},  // any swapped fit is "clearly better"
};

// A walking frame the initialisation accepts with the default checks (init_test's fit_from case).
constexpr int kGoodFrame = 21;

}  // namespace

TEST_CASE("each refusal check refuses the initialisation through init.silhouette, by its own name",
          "[init]") {
  const test::RenderedFrames capture(rigPreset("he4"));
  const auto walk = builtinMotion("walk", 60, 60);
  auto attempt = [&](const char* option, const char* value) {
    auto stage = builtinStages().create("init.silhouette");
    stage->options().set("template_after", "0");
    if (option) stage->options().set(option, value);
    stage->initialize(capture.context());
    FrameContext frame = capture.frame(walk.frames[kGoodFrame], kGoodFrame);
    const test::CapturedLog log;
    const PosePayload p = std::get<PosePayload>(stage->process(frame.cloud(), frame));
    return std::make_pair(p, log.text());
  };
  REQUIRE_FALSE(attempt(nullptr, nullptr).first.pose.empty());
  for (const Forced& f : kForced) {
    CAPTURE(f.option);
    const auto [pose, log] = attempt(f.option, f.value);
    CHECK(pose.pose.empty());
    CHECK_THAT(
        log, Catch::Contains("frame 21 not usable: " + std::string(initCheckName(f.check)) + ":"));
  }
}

TEST_CASE(
    "each refusal check refuses a re-initialisation through track.hierarchical, by its own name",
    "[tracking]") {
  const test::RenderedFrames capture(rigPreset("he4"));
  const auto walk = builtinMotion("walk", 60, 60);
  auto reinitialise = [&](const char* option, const char* value) {
    auto stage = builtinStages().create("track.hierarchical");
    stage->options().set("reinit_fitness",
                         "0.99");  // every tracked frame asks for a re-initialisation
    stage->options().set("reinit_retry_frames", "0");
    if (option) stage->options().set(option, value);
    stage->initialize(capture.context());
    // Started from the truth one frame before.
    PosePayload start;
    start.frame = kGoodFrame - 1;
    start.pose = walk.frames[kGoodFrame - 1];
    start.model = BodyModel::fromSkeleton(start.pose);
    start.reinitialised = true;
    FrameContext first = capture.frame(start.pose, start.frame);
    stage->process(start, first);
    PosePayload next;
    next.frame = kGoodFrame;
    FrameContext frame = capture.frame(walk.frames[kGoodFrame], kGoodFrame);
    const test::CapturedLog log;
    const PosePayload p = std::get<PosePayload>(stage->process(next, frame));
    return std::make_pair(p, log.text());
  };
  // With the defaults the attempt is made and not refused by any check.
  const auto [ok_pose, ok_log] = reinitialise(nullptr, nullptr);
  CHECK_FALSE(ok_pose.pose.empty());
  CHECK_THAT(ok_log, Catch::Contains("frame 21: fitness") && !Catch::Contains("refused") &&
                         !Catch::Contains("failed"));
  for (const Forced& f : kForced) {
    CAPTURE(f.option);
    const auto [pose, log] = reinitialise(f.option, f.value);
    CHECK_FALSE(pose.pose.empty());  // the tracked pose is kept
    const std::string name = initCheckName(f.check);
    // A standing check refuses already the paper's 3D pose ("failed"); the fitted-pose checks
    // refuse after the fit ("refused").
    const bool fitted = f.check == InitCheck::KneesForward || f.check == InitCheck::LegsSides;
    CHECK_THAT(log, Catch::Contains("frame 21: re-initialisation " +
                                    std::string(fitted ? "refused: " : "failed: ") + name + ":"));
  }
}

TEST_CASE("the refusal checks' options are range-checked, naming the option", "[init]") {
  for (const char* stage_type : {"init.silhouette", "track.hierarchical"}) {
    auto stage = builtinStages().create(stage_type);
    stage->options().set("check_shin_down_cos", "1.5");
    CHECK_THROWS_WITH(stage->validate(),
                      Catch::Contains("check_shin_down_cos") && Catch::Contains("[0, 1]"));
  }
}

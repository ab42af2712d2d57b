#include "voxcap/init/init_stage.h"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "voxcap/core/state_codec.h"
#include "voxcap/detection/detection_csv.h"
#include "voxcap/io/dataset.h"
#include "voxcap/io/joints_csv.h"

namespace voxcap {

namespace fs = std::filesystem;

void InitStage::declareOptions(Options& options) {
  InitAttemptOptions& a = attempt_options_;
  options.add("torso_threshold",
              "torso pixels: distance transform above this fraction of its maximum",
              &a.torso_threshold, InitAttemptOptions{}.torso_threshold);
  options.add("every_frame", "initialise on every frame (the no-tracking baseline)", &every_frame_,
              false);
  options.add("start",
              "how a frame is initialised: paper (Sec. 3, from one view's 2D skeleton, in a pose "
              "with the limbs apart) or detection (the head, hands and feet found in the voxels, "
              "in any pose; detection_init.h)",
              &start_, std::string("paper"));
  options.add("fit_body", "fit the initial pose to the frame's voxels (ours, body_fit.h)",
              &a.fit_body, true);
  options.add(
      "headings",
      "with start: detection, the facings tried, evenly round the circle (detection_init.h)",
      &a.headings, InitAttemptOptions{}.headings);
  options.add("template_after",
              "after this many unusable frames, initialise from a standing template fitted to the "
              "voxels (ours, template_init.h; 0: never)",
              &template_after_, 30);
  options.add("max_tries", "frames to try before giving up on initialisation", &max_tries_, 120);
  options.add("fit_from",
              "diagnostic: a joints.csv whose pose of each frame the body fit starts from, instead "
              "of the initialiser's (given the truth: the fit's own error floor); empty: off",
              &fit_from_, "");
  declareInitCheckOptions(options, a.limits);
}

void InitStage::checkOptions() const {
  const double t = attempt_options_.torso_threshold;
  if (!(t > 0 && t < 1)) throw optionError("torso_threshold", "must be between 0 and 1");
  if (max_tries_ < 1) throw optionError("max_tries", "must be at least 1");
  if (attempt_options_.headings < 1) throw optionError("headings", "must be at least 1");
  if (template_after_ < 0) throw optionError("template_after", "must be 0 (never) or more");
  InitStart start;
  try {
    start = parseInitStart(start_);
  } catch (const Error& e) {
    throw optionError("start", e.what());
  }
  if (start == InitStart::Detection && !fit_from_.empty())
    throw optionError("fit_from", "sets where the paper's body fit starts: needs start: paper");
  if (!fit_from_.empty() && !attempt_options_.fit_body)
    throw optionError("fit_from", "needs fit_body: it sets where the body fit starts");
  if (const auto p = initCheckLimitsProblem(attempt_options_.limits))
    throw optionError(p->option, p->problem);
}

void InitStage::prepare(const StageContext& context) {
  attempt_ = std::make_unique<InitAttempt>(context, attempt_options_);
  start_kind_ = parseInitStart(start_);
  done_ = false;
  tries_ = 0;
  fit_from_poses_.clear();
  if (!fit_from_.empty()) {
    try {
      for (const PoseRow& row : readJointsCsv(fit_from_)) fit_from_poses_[row.frame] = row.pose;
    } catch (const Error& e) {
      throw optionError("fit_from", e.what());
    }
  }
}

Payload InitStage::run(const Payload& input, FrameContext& frame) {
  const CloudPayload& cloud = std::get<CloudPayload>(input);
  PosePayload out;
  out.frame = cloud.frame;
  if (done_ && !every_frame_) return out;
  const SilhouetteSet& sil = frame.silhouettes();
  FitStart start;
  if (!fit_from_.empty()) {
    const auto it = fit_from_poses_.find(cloud.frame);
    start.pose = it == fit_from_poses_.end() ? nullptr : &it->second;
    start.source = fit_from_;
  }
  const InitOutcome r = attempt_->attempt(start_kind_, cloud, sil, nullptr, nullptr,
                                          fit_from_.empty() ? nullptr : &start);
  if (!dumpDir().empty()) {
    if (r.from_detection)
      dumpDetection(r.detection, cloud.frame);
    else
      Initializer::dump(r.paper, cloud.frame, dumpDir());
  }
  if (!r.ok()) return refused(cloud, sil, r.refusal);
  if (!done_) {
    if (r.from_detection)
      spdlog::info("init.silhouette: initialised on frame {} from the detected extremities",
                   cloud.frame);
    else
      spdlog::info("init.silhouette: initialised on frame {} from camera {}", cloud.frame,
                   attempt_->context().rig.cameras[r.paper.view].name);
  }
  return initialised(cloud.frame, r.pose, r.model);
}

void InitStage::dumpDetection(const BodyDetection& detection, int frame) const {
  fs::create_directories(dumpDir());
  writeDetectionCsv(detection,
                    (fs::path(dumpDir()) / frameFileName(frame, "_extremities.csv")).string());
}

PosePayload InitStage::refused(const CloudPayload& cloud, const SilhouetteSet& sil,
                               const Refusal& refusal) {
  PosePayload out;
  out.frame = cloud.frame;
  ++tries_;
  if (every_frame_) return out;
  spdlog::info("init.silhouette: frame {} not usable: {}", cloud.frame, refusal.text());
  if (template_after_ > 0 && tries_ >= template_after_) {
    const InitOutcome t = attempt_->standingTemplate(cloud, sil);
    if (t.ok()) {
      spdlog::info(
          "init.silhouette: initialised on frame {} from a standing template ({}), after {} frames "
          "the "
          "paper's initialisation could not use",
          cloud.frame, t.note, tries_);
      return initialised(cloud.frame, t.pose, t.model);
    }
    spdlog::info("init.silhouette: frame {}: the template did not fit either: {}", cloud.frame,
                 t.refusal.detail);
  }
  if (tries_ >= max_tries_)
    throw Error("no frame usable for initialisation in " + std::to_string(tries_) + " tries");
  return out;
}

PosePayload InitStage::initialised(int frame, const Skeleton& pose, const BodyModel& model) {
  done_ = true;
  PosePayload out;
  out.frame = frame;
  out.pose = pose;
  out.model = model;
  out.reinitialised = true;
  out.fitness = 1.0;
  return out;
}

std::string InitStage::saveState() const { return StateWriter().flag(done_).integer(tries_).str(); }

void InitStage::restoreState(const std::string& state) {
  StateReader in(state);
  done_ = in.flag();
  tries_ = static_cast<int>(in.integer());
}

}  // namespace voxcap

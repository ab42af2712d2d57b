#include "voxcap/init/init_stage.h"

#include <spdlog/spdlog.h>

#include "voxcap/carving/voxel_grid.h"
#include "voxcap/core/state_codec.h"
#include "voxcap/fitting/silhouette_rays.h"
#include "voxcap/init/body_fit.h"
#include "voxcap/init/pose3d.h"
#include "voxcap/init/template_init.h"
#include "voxcap/io/joints_csv.h"

namespace voxcap {

void InitStage::declareOptions(Options& options) {
  options.add("torso_threshold", "torso pixels: distance transform above this fraction of its maximum", &torso_threshold_, 0.5);
  options.add("every_frame", "initialise on every frame (the no-tracking baseline)", &every_frame_, false);
  options.add("fit_body", "fit the initial pose to the frame's voxels (ours, body_fit.h)", &fit_body_, true);
  options.add("template_after", "after this many unusable frames, initialise from a standing template fitted to the voxels (ours, template_init.h; 0: never)", &template_after_, 30);
  options.add("max_tries", "frames to try before giving up on initialisation", &max_tries_, 120);
  options.add("fit_from", "diagnostic: a joints.csv whose pose of each frame the body fit starts from, instead of the initialiser's (given the truth: the fit's own error floor); empty: off", &fit_from_, "");
}

void InitStage::checkOptions() const {
  if (!(torso_threshold_ > 0 && torso_threshold_ < 1)) throw optionError("torso_threshold", "must be between 0 and 1");
  if (max_tries_ < 1) throw optionError("max_tries", "must be at least 1");
  if (template_after_ < 0) throw optionError("template_after", "must be 0 (never) or more");
  if (!fit_from_.empty() && !fit_body_) throw optionError("fit_from", "needs fit_body: it sets where the body fit starts");
}

void InitStage::prepare(const StageContext& context) {
  context_ = context;
  volume_ = captureVolume(context.rig);
  initializer_.reset();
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

bool InitStage::startFromFile(int frame, Skeleton& pose, BodyModel& model, std::string& reason) const {
  const auto it = fit_from_poses_.find(frame);
  if (it == fit_from_poses_.end() || !it->second.complete()) {
    reason = "fit_from: " + fit_from_ + " has no complete pose for frame " + std::to_string(frame);
    return false;
  }
  pose = it->second;
  model.updateLengths(pose);
  return true;
}

Payload InitStage::run(const Payload& input, FrameContext& frame) {
  const CloudPayload& cloud = std::get<CloudPayload>(input);
  PosePayload out;
  out.frame = cloud.frame;
  if (done_ && !every_frame_) return out;
  const SilhouetteSet* sil = frame.silhouettes();
  if (!sil) throw Error("init.silhouette needs a silhouette stage earlier in the pipeline");
  if (!initializer_ || voxel_size_ != cloud.voxel_size) {
    InitOptions o;
    o.skeleton2d.torso_threshold = torso_threshold_;
    o.voxel_size = cloud.voxel_size;
    voxel_size_ = cloud.voxel_size;
    initializer_ = std::make_unique<Initializer>(context_.rig, o, context_.cache_dir);
  }
  const InitResult r = initializer_->run(*sil);
  if (!dumpDir().empty()) Initializer::dump(r, cloud.frame, dumpDir());
  if (!r.ok) return refused(cloud, *sil, r.reason);
  Skeleton pose = r.pose;
  BodyModel model = r.model;
  if (fit_body_ && cloud.cloud) {
    BodyFitOptions o;
    o.volume = volume_;
    o.across = r.across;
    o.height = r.height;
    if (!fit_from_.empty()) {
      std::string why;
      if (!startFromFile(cloud.frame, pose, model, why)) return refused(cloud, *sil, why);
      o.height = 0;            // the file's bone lengths kept, the arms' too
      o.square_torso = false;  // and its shoulders and hips as they are
    }
    const std::vector<Ray> rays = silhouetteRays(context_.rig.cameras, sil->masks);
    fitBodyToVoxels(*cloud.cloud, cloud.voxel_size, pose, model, o, rays);
    // The fit can turn a poorly labelled limb further wrong (a shin pulled up by phantom voxels).
    // And legs whose sides the voxels say are the other way round (a stride with the feet in line);
    // not asked of a start from a file.
    const std::string problem = fit_from_.empty()
                                    ? fittedBodyProblem(*cloud.cloud, cloud.voxel_size, pose, model, r.height, o, rays)
                                    : fittedPoseProblem(pose, r.height);
    if (!problem.empty()) return refused(cloud, *sil, "the fitted pose: " + problem);
  }
  if (!done_) spdlog::info("init.silhouette: initialised on frame {} from camera {}", cloud.frame, context_.rig.cameras[r.view].name);
  return initialised(cloud.frame, pose, model);
}

PosePayload InitStage::refused(const CloudPayload& cloud, const SilhouetteSet& sil, const std::string& reason) {
  PosePayload out;
  out.frame = cloud.frame;
  ++tries_;
  if (every_frame_) return out;
  spdlog::info("init.silhouette: frame {} not usable: {}", cloud.frame, reason);
  if (template_after_ > 0 && tries_ >= template_after_ && cloud.cloud) {
    const TemplateInit t = initFromTemplate(*cloud.cloud, cloud.voxel_size, context_.rig.subject_height.value_or(0.0),
                                            silhouetteRays(context_.rig.cameras, sil.masks), volume_);
    if (t.ok) {
      spdlog::info("init.silhouette: initialised on frame {} from a standing template ({}), after {} frames the "
                   "paper's initialisation could not use",
                   cloud.frame, t.reason, tries_);
      return initialised(cloud.frame, t.pose, t.model);
    }
    spdlog::info("init.silhouette: frame {}: the template did not fit either: {}", cloud.frame, t.reason);
  }
  if (tries_ >= max_tries_) throw Error("no frame usable for initialisation in " + std::to_string(tries_) + " tries");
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

#include "voxcap/tracking/track_stage.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "voxcap/fitting/arm_prior.h"
#include "voxcap/fitting/silhouette_rays.h"
#include "voxcap/io/cloud_io.h"
#include "voxcap/pipeline/dump_writer.h"
#include "voxcap/plot/pose_overlay.h"

namespace fs = std::filesystem;

namespace {
// The dumped model surface's sample spacing, metres (one voxel at the default 2 cm).
constexpr double kDumpSurfaceSpacing = 0.02;
}  // namespace

namespace voxcap {

void TrackStage::declareOptions(Options& o) {
  TrackerOptions& t = tracker_options_;
  const TrackerOptions d;
  o.add("labelling",
        "voxel labelling: mahalanobis (paper Eq. 5) or cylinder (distance to the model)",
        &labelling_, std::string("mahalanobis"));
  o.add("constant_velocity",
        "predict by moving the body with the root's last displacement instead of X_t = X_{t-1}",
        &t.constant_velocity, d.constant_velocity);
  o.add("limb_icp",
        "the paper's constrained ICP per limb segment (Sec. 4.3 step 3); off saves about 2 ms a "
        "frame, and the default is then about 8 mm worse on hard masks (docs/method.md)",
        &t.limb_icp, d.limb_icp);
  o.add("articulated_fit",
        "refine all segments together so model and voxels agree both ways (ours, docs/method.md)",
        &t.articulated_fit, d.articulated_fit);
  o.add("detection_seeds",
        "also start the articulated fit from the limbs reaching for the hands and feet detected in "
        "the frame (tracking/detection_seeds.h); the lowest cost wins",
        &t.detection_seeds, d.detection_seeds);
  o.add("hanging_start",
        "also start the articulated fit with both arms hanging along the torso: arms held against "
        "the body leave no hands to detect (docs/method.md); the lowest cost wins",
        &t.hanging_start, d.hanging_start);
  o.add(
      "hinge_weight",
      "the articulated fit's cost per unit^2 of a knee bent forwards or a hanging elbow bent "
      "backwards (the sine past 0.05); it tells the body from the same body facing the other way, "
      "which facing_start tries each frame (docs/method.md); 0: off",
      &t.articulated.hinge_weight, d.articulated.hinge_weight);
  o.add("voxel_weight",
        "the articulated fit's weight on explaining every voxel, against the silhouettes' and the "
        "model-in-voxels terms; the phantom volume of few cameras pulls limbs at 1 "
        "(docs/method.md, \"The voxels' weight\")",
        &t.articulated.voxel_weight, d.articulated.voxel_weight);
  o.add(
      "floor",
      "the articulated fit asks model points below the capture volume's floor to lie near voxels, "
      "as the initial fit does, so that a leg cannot sink through the floor (docs/method.md)",
      &t.articulated.floor, d.articulated.floor);
  o.add("knee_plane_weight",
        "the articulated fit's cost per unit^2 of a shin's share sideways, along the hips' "
        "left-right square to its thigh: knees bend in the hips' forward plane, which tells a "
        "round torso's turn about its axis (docs/method.md); 0: off",
        &t.articulated.knee_plane_weight, d.articulated.knee_plane_weight);
  o.add("arm_prior",
        "a CSV of arm poses (fitting/arm_prior.h, written by voxcap arm-prior), relative to the "
        "pipeline file's folder: the articulated fit's cost takes each arm's distance to the "
        "nearest, so that an arm the voxels leave ambiguous takes a pose people take; empty: off",
        &arm_prior_, std::string());
  o.add("arm_prior_weight",
        "the articulated fit's cost per unit^2 of an arm's distance to the arm prior's nearest "
        "pose (two unit directions, upper arm and forearm, in the torso's frame)",
        &t.articulated.arm_prior_weight, d.articulated.arm_prior_weight);
  o.add("arm_prior_reach",
        "the arm prior's distance is capped here: a pose farther than this from every held pose "
        "costs the same, so that a motion the prior has not seen is not pulled towards it",
        &t.articulated.arm_prior_reach, d.articulated.arm_prior_reach);
  o.add("shoulder_slide_weight",
        "the articulated fit lets each shoulder slide along the torso, as a raised arm lifts it, "
        "against a spring towards its resting height: cost per metre^2 (docs/method.md, \"The "
        "shoulder's rise\"); 0: the shoulders stay fixed on the torso",
        &t.articulated.shoulder_slide_weight, d.articulated.shoulder_slide_weight);
  o.add("facing_start",
        "also score each frame's pose with its left and right swapped (the body facing the other "
        "way): the hinge cost's difference, summed over the frames, turns the body round when it "
        "falls below 0 (docs/method.md)",
        &t.facing_start, d.facing_start);
  o.add("seed_coarsen",
        "the seeds' detection on voxels this many times the grid's size (2: 8 times fewer voxels, "
        "faster, the extremities rougher; docs/method.md)",
        &t.seed_coarsen, d.seed_coarsen);
  o.add("global_fit",
        "global SVD fit of the model to the surface voxels (paper Eq. 6); off by default: it "
        "lowers the residual but moves joints away on our data (docs/method.md)",
        &t.global_fit, d.global_fit);
  o.add("surface_for_limbs", "track limbs on middle and surface voxels (the paper: middle only)",
        &t.surface_for_limbs, d.surface_for_limbs);
  o.add("reinit_fitness",
        "re-initialise when the fraction of voxels explained falls below this (docs/method.md)",
        &reinit_fitness_, 0.37);
  o.add("max_pair_distance", "ICP pairs farther apart than this (metres) are rejected",
        &max_pair_distance_, static_cast<double>(d.limb.max_distance));
  o.add("icp_iterations", "ICP iterations per limb segment (the articulated fit refines after it)",
        &t.limb.iterations, d.limb.iterations);
  o.add("limb_estimator",
        "the limb ICP's rotation about the joint: svd (closed form) or lm (pcl's "
        "TransformationEstimationLM with a pivot warp)",
        &limb_estimator_, std::string("svd"));
  o.add("head_search", "radius (metres) around the previous head searched for the crust template",
        &t.head.search_radius, d.head.search_radius);
  o.add("refine_passes",
        "tracking passes on the frame of an (re)initialisation, to correct the initial skeleton",
        &refine_passes_, 3);
  o.add("fault_ratio",
        "a frame with under this fraction (or over its inverse) of the recent median voxel count "
        "is an input fault, skipped",
        &t.fault_ratio, d.fault_ratio);
  o.add("fault_frames",
        "input-fault frames skipped in a row at most; a change that lasts longer is taken as the "
        "subject's",
        &t.fault_frames, d.fault_frames);
  o.add("fault_cover",
        "a frame whose voxels lie within fault_reach of less than this fraction of the fitted "
        "body's surface is an input fault, skipped",
        &t.fault_cover, d.fault_cover);
  o.add("reinit_after_faults",
        "re-initialise on the first good frame after this many input-fault frames (the prediction "
        "is that old), keeping the re-initialisation if it succeeds",
        &reinit_after_faults_, 5);
  o.add("reinit_retry_frames",
        "after a re-initialisation that is refused or not kept, frames tracked before the next "
        "attempt (the initialiser's reasons last several frames)",
        &reinit_retry_frames_, 5);
  o.add("reinit_start",
        "how a re-initialisation finds the pose: paper (Sec. 3, then the standing template after "
        "input faults) or detection (the head, hands and feet found in the voxels, any pose; "
        "init/detection_init.h)",
        &reinit_start_, std::string("paper"));
  o.add(
      "torso_extension",
      "metres below the pelvis joint that the torso's solid reaches (the buttocks and hips, "
      "which the thighs' cylinders leave unexplained); 0: the paper's torso, ending at the pelvis",
      &t.torso_extension, d.torso_extension);
  o.add("subject_model",
        "fit the subject's bone lengths and limb radii over the tracked frames "
        "(fitting/subject_model.h) instead of keeping the initialisation's",
        &t.subject_model, d.subject_model);
  o.add("subject_every", "frames between two that the subject model observes", &t.subject_every,
        d.subject_every);
  o.add("subject_settle",
        "after this many frames observed by the subject model, the frames between two observed "
        "ones double, and again after as many more (at most 64 times subject_every); 0: never",
        &t.subject_settle, d.subject_settle);
  o.add("subject_fitness", "the least fitness of a frame the subject model observes",
        &t.subject_fitness, d.subject_fitness);
  o.add("subject_prior",
        "the start's dimensions weigh as this many frames' observations in the subject model "
        "(0: the frames alone decide; docs/method.md)",
        &t.subject.prior_frames, d.subject.prior_frames);
  o.add("subject_warmup", "frames the subject model observes before it first changes the model",
        &t.subject.warmup, d.subject.warmup);
  o.add("torso_delta", "radius delta (metres) of the sampled root disc of the torso direction set",
        &t.torso.delta, d.torso.delta);
  declareInitCheckOptions(o, attempt_options_.limits);
}

void TrackStage::checkOptions() const {
  try {
    parseLabelMethod(labelling_);
  } catch (const Error& e) {
    throw optionError("labelling", e.what());
  }
  const TrackerOptions& t = tracker_options_;
  if (!(reinit_fitness_ >= 0 && reinit_fitness_ < 1))
    throw optionError("reinit_fitness", "must be in [0, 1)");
  requirePositive("max_pair_distance", max_pair_distance_);
  requirePositive("head_search", t.head.search_radius);
  requirePositive("torso_delta", t.torso.delta);
  if (t.seed_coarsen < 1) throw optionError("seed_coarsen", "must be at least 1");
  requireNonNegative("voxel_weight", t.articulated.voxel_weight);
  requireNonNegative("shoulder_slide_weight", t.articulated.shoulder_slide_weight);
  requireNonNegative("knee_plane_weight", t.articulated.knee_plane_weight);
  requireNonNegative("arm_prior_weight", t.articulated.arm_prior_weight);
  requirePositive("arm_prior_reach", t.articulated.arm_prior_reach);
  requireNonNegative("torso_extension", t.torso_extension);
  if (t.subject_every < 1) throw optionError("subject_every", "must be at least 1");
  if (t.subject_settle < 0) throw optionError("subject_settle", "must be 0 or more");
  if (t.subject.warmup < 1) throw optionError("subject_warmup", "must be at least 1");
  requireNonNegative("subject_prior", t.subject.prior_frames);
  if (!(t.subject_fitness >= 0 && t.subject_fitness <= 1))
    throw optionError("subject_fitness", "must be in [0, 1]");
  if (t.limb.iterations < 1) throw optionError("icp_iterations", "must be at least 1");
  try {
    parseLimbEstimator(limb_estimator_);
  } catch (const Error& e) {
    throw optionError("limb_estimator", e.what());
  }
  requireNonNegative("refine_passes", refine_passes_);
  if (!(t.fault_ratio > 0 && t.fault_ratio <= 1))
    throw optionError("fault_ratio", "must be in (0, 1]");
  requireNonNegative("fault_frames", t.fault_frames);
  if (!(t.fault_cover >= 0 && t.fault_cover <= 1))
    throw optionError("fault_cover", "must be in [0, 1]");
  if (reinit_after_faults_ < 1) throw optionError("reinit_after_faults", "must be at least 1");
  requireNonNegative("reinit_retry_frames", reinit_retry_frames_);
  try {
    parseInitStart(reinit_start_);
  } catch (const Error& e) {
    throw optionError("reinit_start", e.what());
  }
  if (const auto p = initCheckLimitsProblem(attempt_options_.limits))
    throw optionError(p->option, p->problem);
}

void TrackStage::prepare(const StageContext& context) {
  context_ = context;
  TrackerOptions o = tracker_options_;
  o.labelling = parseLabelMethod(labelling_);
  o.limb.max_distance = static_cast<float>(max_pair_distance_);
  o.limb.estimator = parseLimbEstimator(limb_estimator_);
  o.articulated.volume = captureVolume(context.rig);
  if (!arm_prior_.empty()) {
    const fs::path path = fs::path(context.pipeline_dir) / arm_prior_;
    try {
      o.articulated.arm_prior = std::make_shared<ArmPosePrior>(ArmPosePrior::read(path.string()));
    } catch (const Error& e) {
      throw optionError("arm_prior", e.what());
    }
  }
  tracker_ = std::make_unique<HierarchicalTracker>(o);
  attempt_ = std::make_unique<InitAttempt>(context, attempt_options_);
  reinit_kind_ = parseInitStart(reinit_start_);
  lost_ = false;
}

std::vector<Ray> TrackStage::frameRays(const FrameContext& frame) const {
  return silhouetteRays(context_.rig.cameras, frame.silhouettes().masks);
}

PosePayload TrackStage::refineInitial(const PosePayload& initial, const CloudPayload& cloud,
                                      const std::vector<Ray>& rays) {
  PosePayload out = initial;
  if (!cloud.cloud) return out;
  for (int pass = 0; pass < refine_passes_; ++pass) {
    const TrackResult r = tracker_->track(*cloud.cloud, cloud.grid, rays);
    if (!r.ok) break;
    out.pose = r.pose;
    out.fitness = r.fitness;
  }
  return out;
}

PosePayload TrackStage::reinitialise(const FrameContext& frame, const std::vector<Ray>& rays,
                                     bool from_template) {
  const CloudPayload& cloud = frame.cloud();
  const int f = cloud.frame;
  PosePayload out;
  out.frame = f;
  // The subject stays who the first initialisation found: its bone lengths and radii are kept.
  const KnownSubject subject{tracker_->pose(), tracker_->model()};
  const KnownSubject* known = tracker_->initialised() ? &subject : nullptr;
  InitOutcome r = attempt_->attempt(reinit_kind_, cloud, frame.silhouettes(), &rays, known);
  if (!r.ok() && !r.paper.ok) {  // refused before any fit (the paper's steps, or no detection)
    // After a run of input faults (the prediction that many frames old), as at the start
    // (init.silhouette's template_after): a standing template fitted to the voxels. Not on every
    // low-fitness frame: there the template often explains the voxels better than the tracked pose
    // and is further from the truth (docs/method.md).
    std::optional<InitOutcome> t;
    if (from_template && known)
      t = attempt_->standingTemplate(cloud, frame.silhouettes(), &rays, known);
    if (!t || !t->ok()) {
      spdlog::info("track.hierarchical: frame {}: re-initialisation failed: {}", f,
                   r.refusal.text());
      return out;
    }
    spdlog::info(
        "track.hierarchical: frame {}: re-initialising from a standing template (the paper's: {})",
        f, r.refusal.text());
    r = *t;
  } else if (!r.ok()) {
    spdlog::info("track.hierarchical: frame {}: re-initialisation refused: {}", f,
                 r.refusal.text());
    return out;
  }
  tracker_->reset(r.pose, r.model, known != nullptr);
  out.pose = r.pose;
  out.model = r.model;
  out.reinitialised = true;
  out = refineInitial(out, cloud, rays);
  spdlog::info("track.hierarchical: frame {}: re-initialised (fitness {:.2f})", f, out.fitness);
  return out;
}

Payload TrackStage::run(const Payload& input, FrameContext& frame) {
  const PosePayload& in = std::get<PosePayload>(input);
  const CloudPayload& cloud = frame.cloud();
  if (in.reinitialised && !in.pose.empty() && in.model) {
    tracker_->reset(in.pose, *in.model);
    lost_ = false;
    return refineInitial(in, cloud, frameRays(frame));
  }
  PosePayload out;
  out.frame = in.frame;
  if (!tracker_->initialised() || !cloud.cloud) return out;
  // Once a frame, for every fit below.
  const std::vector<Ray> frame_rays = frameRays(frame);
  if (lost_) {
    out = reinitialise(frame, frame_rays);
    out.frame = in.frame;
    lost_ = out.pose.empty();
    return out;
  }
  const TrackResult r = tracker_->track(*cloud.cloud, cloud.grid, frame_rays);
  if (!dumpDir().empty()) dumpFrame(r, frame, r.ok ? r.pose : Skeleton(), in.frame);
  if (!r.ok) {
    spdlog::info("track.hierarchical: frame {}: {}", in.frame, r.note);
    if (!tracker_->initialised()) lost_ = true;
    return out;
  }
  out.fitness = r.fitness;
  out.model = tracker_->model();
  out.pose = r.pose;
  const bool stale = r.after_faults >= reinit_after_faults_;
  // A failed attempt is seldom followed by a good one on the next frame: the initialiser's reasons
  // (an arm by the torso, no junction between two parts) last for several frames. So attempts wait
  // `reinit_retry_frames` after one that is refused or not kept (not after faults: the prediction
  // is stale then).
  const bool may_retry = retry_wait_ == 0;
  if (retry_wait_ > 0) --retry_wait_;
  if ((r.fitness < reinit_fitness_ && may_retry) || stale) {
    // Re-initialise, but keep whichever of the two explains the voxels better; after a run of input
    // faults the re-initialisation, if it succeeds: the prediction is that many frames old, and
    // tracking from it may lock on wrongly.
    if (stale)
      spdlog::info("track.hierarchical: frame {}: {} frames skipped before it, re-initialising",
                   in.frame, r.after_faults);
    else
      spdlog::info("track.hierarchical: frame {}: fitness {:.2f} below {:.2f}, re-initialising",
                   in.frame, r.fitness, reinit_fitness_);
    const HierarchicalTracker tracked = *tracker_;
    PosePayload re = reinitialise(frame, frame_rays, stale);
    re.frame = in.frame;
    if (!re.pose.empty() && (re.fitness > r.fitness || (stale && re.fitness >= reinit_fitness_)))
      return re;
    retry_wait_ = reinit_retry_frames_;
    if (!re.pose.empty())
      spdlog::info("track.hierarchical: frame {}: kept the tracked pose (fitness {:.2f} vs {:.2f})",
                   in.frame, r.fitness, re.fitness);
    *tracker_ = tracked;
  }
  return out;
}

void TrackStage::dumpFrame(const TrackResult& r, const FrameContext& frame, const Skeleton& pose,
                           int f) const {
  fs::create_directories(dumpDir());
  const std::string stem = (fs::path(dumpDir()) / frameFileName(f, "")).string();
  savePcd(stem + "_labelled.pcd", r.labelled);
  if (pose.empty()) return;
  LabelledCloud model;
  for (const ModelPoint& p : tracker_->model().sampleSurface(pose, kDumpSurfaceSpacing))
    model.push_back(
        VoxelPoint(static_cast<float>(p.position.x()), static_cast<float>(p.position.y()),
                   static_cast<float>(p.position.z()), static_cast<std::uint32_t>(idx(p.part))));
  savePcd(stem + "_model.pcd", model);
  const SilhouetteSet& sil = frame.silhouettes();
  for (std::size_t c = 0; c < sil.masks.size() && c < context_.rig.cameras.size(); ++c) {
    if (sil.masks[c].empty()) continue;
    const Camera& cam = context_.rig.cameras[c];
    const cv::Mat img = drawPoseOverlay(cam, sil.masks[c], pose, &tracker_->model());
    cv::imwrite(stem + "_" + cam.name + ".png", img);
  }
}

std::string TrackStage::saveState() const {
  StateWriter out;
  out.flag(lost_).integer(retry_wait_);
  tracker_->save(out);
  return out.str();
}

void TrackStage::restoreState(const std::string& state) {
  StateReader in(state);
  lost_ = in.flag();
  retry_wait_ = in.integer();
  tracker_->restore(in);
}

}  // namespace voxcap

#include "voxcap/tracking/track_stage.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "voxcap/carving/voxel_grid.h"
#include "voxcap/init/body_fit.h"
#include "voxcap/init/pose3d.h"
#include "voxcap/init/template_init.h"
#include "voxcap/io/cloud_io.h"
#include "voxcap/pipeline/dump_writer.h"
#include "voxcap/plot/pose_overlay.h"

namespace fs = std::filesystem;

namespace voxcap {

void TrackStage::declareOptions(Options& o) {
  o.add("labelling", "voxel labelling: mahalanobis (paper Eq. 5) or cylinder (distance to the model)", &labelling_,
        std::string("mahalanobis"));
  o.add("constant_velocity", "predict by moving the body with the root's last displacement instead of X_t = X_{t-1}", &constant_velocity_, false);
  o.add("articulated_fit", "refine all segments together so model and voxels agree both ways (ours, docs/method.md)", &articulated_fit_, true);
  o.add("global_fit", "global SVD fit of the model to the surface voxels (paper Eq. 6); off by default: it lowers the residual but moves joints away on our data (docs/method.md)", &global_fit_, false);
  o.add("surface_for_limbs", "track limbs on middle and surface voxels (the paper: middle only)", &surface_for_limbs_, true);
  // 0.37 (0.40 until session 9): tracked frames measured 0.45-0.70 on the clean bench cases and down to
  // 0.34 on the noisy combo, where attempts at 0.37-0.40 were refused or kept for a frame or two and did
  // not help (35.2 mm with them, 32.3 without); the lost frames of MakeHuman 12_03 fall to 0.28.
  o.add("reinit_fitness", "re-initialise when the fraction of voxels explained falls below this", &reinit_fitness_, 0.37);
  o.add("max_pair_distance", "ICP pairs farther apart than this (metres) are rejected", &max_pair_distance_, 0.08);
  o.add("icp_iterations", "ICP iterations per limb segment (4: 12 measured no better, the articulated fit refining after it)", &icp_iterations_, 4);
  o.add("limb_estimator", "the limb ICP's rotation about the joint: svd (closed form) or lm (pcl's TransformationEstimationLM with a pivot warp)",
        &limb_estimator_, std::string("svd"));
  o.add("head_search", "radius (metres) around the previous head searched for the crust template", &head_search_, 0.12);
  o.add("refine_passes", "tracking passes on the frame of an (re)initialisation, to correct the initial skeleton", &refine_passes_, 3);
  o.add("fault_ratio", "a frame with under this fraction (or over its inverse) of the recent median voxel count is an input fault, skipped", &fault_ratio_, 0.6);
  o.add("fault_frames", "input-fault frames skipped in a row at most; a change that lasts longer is taken as the subject's", &fault_frames_, 15);
  o.add("fault_cover", "a frame whose voxels lie within 8 cm of less than this fraction of the fitted body's surface is an input fault, skipped", &fault_cover_, 0.8);
  o.add("reinit_after_faults", "re-initialise on the first good frame after this many input-fault frames (the prediction is that old), keeping the re-initialisation if it succeeds", &reinit_after_faults_, 5);
  o.add("reinit_retry_frames", "after a re-initialisation that is refused or not kept, frames tracked before the next attempt (an attempt costs ~10 ms, ~65 ms when it succeeds)", &reinit_retry_frames_, 5);
  o.add("torso_delta", "radius delta (metres) of the sampled root disc of the torso direction set", &torso_delta_, 0.10);
}

void TrackStage::checkOptions() const {
  try {
    parseLabelMethod(labelling_);
  } catch (const Error& e) {
    throw optionError("labelling", e.what());
  }
  if (!(reinit_fitness_ >= 0 && reinit_fitness_ < 1)) throw optionError("reinit_fitness", "must be in [0, 1)");
  requirePositive("max_pair_distance", max_pair_distance_);
  requirePositive("head_search", head_search_);
  requirePositive("torso_delta", torso_delta_);
  if (icp_iterations_ < 1) throw optionError("icp_iterations", "must be at least 1");
  try {
    parseLimbEstimator(limb_estimator_);
  } catch (const Error& e) {
    throw optionError("limb_estimator", e.what());
  }
  requireNonNegative("refine_passes", refine_passes_);
  if (!(fault_ratio_ > 0 && fault_ratio_ <= 1)) throw optionError("fault_ratio", "must be in (0, 1]");
  requireNonNegative("fault_frames", fault_frames_);
  if (!(fault_cover_ >= 0 && fault_cover_ <= 1)) throw optionError("fault_cover", "must be in [0, 1]");
  if (reinit_after_faults_ < 1) throw optionError("reinit_after_faults", "must be at least 1");
  requireNonNegative("reinit_retry_frames", reinit_retry_frames_);
}

void TrackStage::prepare(const StageContext& context) {
  context_ = context;
  TrackerOptions o;
  o.labelling = parseLabelMethod(labelling_);
  o.constant_velocity = constant_velocity_;
  o.global_fit = global_fit_;
  o.articulated_fit = articulated_fit_;
  o.surface_for_limbs = surface_for_limbs_;
  o.limb.max_distance = static_cast<float>(max_pair_distance_);
  o.limb.iterations = icp_iterations_;
  o.limb.estimator = parseLimbEstimator(limb_estimator_);
  o.head.search_radius = head_search_;
  o.torso.delta = torso_delta_;
  o.fault_ratio = fault_ratio_;
  o.fault_frames = fault_frames_;
  o.fault_cover = fault_cover_;
  o.articulated.volume = captureVolume(context.rig);
  tracker_ = std::make_unique<HierarchicalTracker>(o);
  initializer_.reset();
  lost_ = false;
}

std::vector<Ray> TrackStage::rays(const FrameContext& frame) const {
  const SilhouetteSet* sil = frame.silhouettes();
  return sil ? silhouetteRays(context_.rig.cameras, sil->masks) : std::vector<Ray>{};
}

PosePayload TrackStage::refineInitial(const PosePayload& initial, const FrameContext& frame, const std::vector<Ray>& rays) {
  // The initial skeleton corrected against the same frame's voxels: a few tracking passes.
  const CloudPayload* cloud = frame.cloud();
  PosePayload out = initial;
  if (!cloud || !cloud->cloud) return out;
  for (int pass = 0; pass < refine_passes_; ++pass) {
    const TrackResult r = tracker_->track(*cloud->cloud, cloud->voxel_size, rays);
    if (!r.ok) break;
    out.pose = r.pose;
    out.fitness = r.fitness;
  }
  return out;
}

PosePayload TrackStage::reinitialise(const FrameContext& frame, double voxel_size, int f, const std::vector<Ray>& rays,
                                     bool from_template) {
  PosePayload out;
  out.frame = f;
  const SilhouetteSet* sil = frame.silhouettes();
  if (!sil) return out;
  if (!initializer_ || init_voxel_size_ != voxel_size) {
    InitOptions o;
    o.voxel_size = voxel_size;
    init_voxel_size_ = voxel_size;
    initializer_ = std::make_unique<Initializer>(context_.rig, o, context_.cache_dir);
  }
  const InitResult r = initializer_->run(*sil);
  const CloudPayload* cloud = frame.cloud();
  Skeleton pose = r.pose;
  BodyModel model = r.model;
  if (!r.ok) {
    // After a run of input faults (the prediction that many frames old), as at the start
    // (init.silhouette's template_after): where the paper's initialisation finds no usable view (the
    // arms by the body), a standing template fitted to the voxels. MakeHuman 12_03 (the subject
    // walks into the volume, 15 frames skipped): 87.2 -> 83.3 mm, no frame over 150 mm (3 before).
    // Not on every low-fitness frame: on the noisy combo the templates explained the voxels better
    // than the tracked poses and were worse (35.6 -> 40.7 mm).
    const TemplateInit t = from_template && cloud && cloud->cloud && tracker_->initialised()
                               ? initFromTemplate(*cloud->cloud, voxel_size, context_.rig.subject_height.value_or(0.0), rays,
                                                  tracker_->options().articulated.volume)
                               : TemplateInit{};
    if (!t.ok) {
      spdlog::info("track.hierarchical: frame {}: re-initialisation failed: {}", f, r.reason);
      return out;
    }
    spdlog::info("track.hierarchical: frame {}: re-initialising from a standing template (the paper's: {})", f, r.reason);
    pose = t.pose;
    model = t.model;
  }
  // The subject stays who the first initialisation found: its bone lengths and radii are kept, the
  // new pose taking only its directions from the initialiser; then fitted to the frame's voxels.
  if (tracker_->initialised()) {
    pose = withBoneLengths(pose, tracker_->pose());
    model = tracker_->model();
  }
  if (cloud && cloud->cloud) {
    BodyFitOptions o;
    o.volume = tracker_->options().articulated.volume;
    if (r.ok) o.across = r.across;
    fitBodyToVoxels(*cloud->cloud, voxel_size, pose, model, o, rays);
    // As init.silhouette does: the fit can turn a poorly labelled limb further wrong, and the legs
    // may fit the voxels better the other way round.
    if (const std::string problem = r.ok ? fittedBodyProblem(*cloud->cloud, voxel_size, pose, model, r.height, o, rays) : std::string();
        !problem.empty()) {
      spdlog::info("track.hierarchical: frame {}: re-initialisation refused: the fitted pose: {}", f, problem);
      return out;
    }
  }
  tracker_->reset(pose, model);
  out.pose = pose;
  out.model = model;
  out.reinitialised = true;
  out = refineInitial(out, frame, rays);
  spdlog::info("track.hierarchical: frame {}: re-initialised (fitness {:.2f})", f, out.fitness);
  return out;
}

Payload TrackStage::run(const Payload& input, FrameContext& frame) {
  const PosePayload& in = std::get<PosePayload>(input);
  if (in.reinitialised && !in.pose.empty() && in.model) {
    tracker_->reset(in.pose, *in.model);
    lost_ = false;
    return refineInitial(in, frame, rays(frame));
  }
  PosePayload out;
  out.frame = in.frame;
  const CloudPayload* cloud = frame.cloud();
  if (!tracker_->initialised() || !cloud || !cloud->cloud) return out;
  const std::vector<Ray> frame_rays = rays(frame);  // once a frame, for every fit below
  if (lost_) {
    out = reinitialise(frame, cloud->voxel_size, in.frame, frame_rays);
    lost_ = out.pose.empty();
    return out;
  }
  const TrackResult r = tracker_->track(*cloud->cloud, cloud->voxel_size, frame_rays);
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
  // (an arm by the torso, no junction between two parts) last for several frames. The attempts wait
  // `reinit_retry_frames` after one that is refused or not kept (not after faults: the prediction is
  // stale then). The bench's noisy combo, at reinit_fitness 0.40: 31 attempts in 300 frames -> 14,
  // the stage 21.1 -> 17.5 ms a frame; the other bench cases make no attempts close together and
  // give the same poses.
  const bool may_retry = retry_wait_ == 0;
  if (retry_wait_ > 0) --retry_wait_;
  if ((r.fitness < reinit_fitness_ && may_retry) || stale) {
    // Re-initialise, but keep whichever of the two explains the voxels better; after a run of input
    // faults the re-initialisation, if it succeeds: the prediction is that many frames old, and
    // tracking from it may lock on wrongly.
    if (stale)
      spdlog::info("track.hierarchical: frame {}: {} frames skipped before it, re-initialising", in.frame, r.after_faults);
    else
      spdlog::info("track.hierarchical: frame {}: fitness {:.2f} below {:.2f}, re-initialising", in.frame, r.fitness,
                   reinit_fitness_);
    const HierarchicalTracker tracked = *tracker_;
    PosePayload re = reinitialise(frame, cloud->voxel_size, in.frame, frame_rays, stale);
    if (!re.pose.empty() && (re.fitness > r.fitness || (stale && re.fitness >= reinit_fitness_))) return re;
    retry_wait_ = reinit_retry_frames_;
    if (!re.pose.empty()) spdlog::info("track.hierarchical: frame {}: kept the tracked pose (fitness {:.2f} vs {:.2f})",
                                       in.frame, r.fitness, re.fitness);
    *tracker_ = tracked;
  }
  return out;
}

void TrackStage::dumpFrame(const TrackResult& r, const FrameContext& frame, const Skeleton& pose, int f) const {
  fs::create_directories(dumpDir());
  const std::string stem = (fs::path(dumpDir()) / frameFileName(f, "")).string();
  savePcd(stem + "_labelled.pcd", r.labelled);
  if (pose.empty()) return;
  LabelledCloud model;
  for (const ModelPoint& p : tracker_->model().sampleSurface(pose, 0.02))
    model.push_back(VoxelPoint(static_cast<float>(p.position.x()), static_cast<float>(p.position.y()),
                               static_cast<float>(p.position.z()), static_cast<std::uint32_t>(idx(p.part))));
  savePcd(stem + "_model.pcd", model);
  const SilhouetteSet* sil = frame.silhouettes();
  if (!sil) return;
  for (std::size_t c = 0; c < sil->masks.size() && c < context_.rig.cameras.size(); ++c) {
    if (sil->masks[c].empty()) continue;
    const Camera& cam = context_.rig.cameras[c];
    const cv::Mat img = drawPoseOverlay(cam, sil->masks[c], pose, &tracker_->model());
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

#include "voxcap/init/init_attempt.h"

#include "voxcap/core/error.h"
#include "voxcap/fitting/silhouette_rays.h"
#include "voxcap/init/body_fit.h"
#include "voxcap/init/detection_init.h"
#include "voxcap/init/template_init.h"

namespace voxcap {

InitStart parseInitStart(const std::string& text) {
  if (text == "paper") return InitStart::Paper;
  if (text == "detection") return InitStart::Detection;
  throw Error("must be paper or detection, got '" + text + "'");
}

InitAttempt::InitAttempt(const StageContext& context, const InitAttemptOptions& options)
    : context_(context), options_(options), volume_(captureVolume(context.rig)) {}

const Initializer& InitAttempt::initializer(const VoxelGrid& grid) {
  if (!initializer_ || grid_ != grid) {
    InitOptions o;
    o.skeleton2d.torso_threshold = options_.torso_threshold;
    o.grid = grid;
    o.limits = options_.limits;
    grid_ = grid;
    initializer_ = std::make_unique<Initializer>(context_.rig, o, context_.cache_dir);
  }
  return *initializer_;
}

const std::vector<Ray>* InitAttempt::raysOf(const SilhouetteSet& sil, const std::vector<Ray>* given,
                                            std::vector<Ray>& own) const {
  if (given) return given;
  own = silhouetteRays(context_.rig.cameras, sil.masks);
  return &own;
}

void InitAttempt::refitAs(const KnownSubject& subject, const CloudPayload& cloud,
                          const std::vector<Ray>& rays, InitOutcome& out) const {
  out.pose = withBoneLengths(out.pose, subject.lengths);
  out.model = subject.model;
  BodyFitOptions o;
  o.volume = volume_;
  fitBodyToVoxels(*cloud.cloud, cloud.grid, out.pose, out.model, o, rays);
}

InitOutcome InitAttempt::attempt(InitStart how, const CloudPayload& cloud, const SilhouetteSet& sil,
                                 const std::vector<Ray>* rays, const KnownSubject* subject,
                                 const FitStart* start) {
  return how == InitStart::Detection ? fromDetection(cloud, sil, rays, subject)
                                     : paper(cloud, sil, rays, subject, start);
}

InitOutcome InitAttempt::paper(const CloudPayload& cloud, const SilhouetteSet& sil,
                               const std::vector<Ray>* rays, const KnownSubject* subject,
                               const FitStart* start) {
  InitOutcome out;
  out.paper = initializer(cloud.grid).run(sil);
  const InitResult& r = out.paper;
  if (!r.ok) {
    out.refusal = {r.check, r.reason};
    return out;
  }
  out.pose = r.pose;
  out.model = r.model;
  if (!options_.fit_body || !cloud.cloud) return out;
  BodyFitOptions o;
  o.volume = volume_;
  o.across = r.across;
  if (start) {
    if (!start->pose || !start->pose->complete()) {
      out.refusal = {InitCheck::StartPose, "fit_from: " + start->source +
                                               " has no complete pose for frame " +
                                               std::to_string(cloud.frame)};
      return out;
    }
    out.pose = *start->pose;  // the file's bone lengths kept, its shoulders and hips as they are
    out.model.updateLengths(out.pose);
    o.square_torso = false;
  } else if (subject) {
    out.pose = withBoneLengths(out.pose, subject->lengths);
    out.model = subject->model;
  } else {
    o.height = r.height;  // a first initialisation measures the arms and the torso
  }
  std::vector<Ray> own;
  rays = raysOf(sil, rays, own);
  fitBodyToVoxels(*cloud.cloud, cloud.grid, out.pose, out.model, o, *rays);
  // The fit can turn a poorly labelled limb further wrong, and the legs' sides may be wrong; a
  // start from a file is known to have them right.
  out.refusal = fittedPoseRefusal(out.pose, r.height, options_.limits);
  if (!out.refusal && !start)
    out.refusal =
        legsSidesRefusal(*cloud.cloud, cloud.grid, out.pose, out.model, o, *rays, options_.limits);
  return out;
}

InitOutcome InitAttempt::fromDetection(const CloudPayload& cloud, const SilhouetteSet& sil,
                                       const std::vector<Ray>* rays, const KnownSubject* subject) {
  InitOutcome out;
  out.from_detection = true;
  if (!cloud.cloud) {
    out.refusal = {InitCheck::Detection, "no voxels"};
    return out;
  }
  std::vector<Ray> own;
  rays = raysOf(sil, rays, own);
  DetectionInitOptions o;
  o.height = context_.rig.subject_height.value_or(0.0);
  o.volume = volume_;
  o.headings = options_.headings;
  const DetectionInit d = initFromDetection(*cloud.cloud, cloud.grid, o, *rays);
  out.detection = d.detection;
  if (!d.ok) {
    out.refusal = {InitCheck::Detection, d.reason};
    return out;
  }
  out.pose = d.pose;
  out.model = d.model;
  if (subject) refitAs(*subject, cloud, *rays, out);
  // The standing checks (fittedPoseRefusal) are not asked: the hypotheses' cost chose this pose,
  // and a run or a squat fails them.
  return out;
}

InitOutcome InitAttempt::standingTemplate(const CloudPayload& cloud, const SilhouetteSet& sil,
                                          const std::vector<Ray>* rays,
                                          const KnownSubject* subject) {
  InitOutcome out;
  out.from_template = true;
  if (!cloud.cloud) {
    out.refusal = {InitCheck::Template, "no voxels"};
    return out;
  }
  std::vector<Ray> own;
  rays = raysOf(sil, rays, own);
  const TemplateInit t = initFromTemplate(
      *cloud.cloud, cloud.grid, context_.rig.subject_height.value_or(0.0), *rays, volume_);
  if (!t.ok) {
    out.refusal = {InitCheck::Template, t.reason};
    return out;
  }
  out.note = t.reason;
  out.pose = t.pose;
  out.model = t.model;
  if (subject) refitAs(*subject, cloud, *rays, out);
  return out;
}

}  // namespace voxcap

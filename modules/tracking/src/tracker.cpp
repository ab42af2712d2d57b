#include "voxcap/tracking/tracker.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "voxcap/core/parallel.h"
#include "voxcap/core/voxel_index.h"
#include "voxcap/tracking/detection_seeds.h"
#include "voxcap/tracking/global_fit.h"
#include "voxcap/tracking/joint_limits.h"
#include "voxcap/tracking/limb_search.h"

namespace voxcap {
namespace {

// A segment longer than this (metres) is a broken pose, sampled as no points.
constexpr double kMaxSegmentLength = 3.0;
// missingLimbs: a limb with under this fraction of its samples near voxels has none.
constexpr double kMinLimbSamplesNear = 0.3;
// Model surface samples, metres apart: for the fitness's support and the cover, and for Eq. (6).
constexpr double kSupportSpacing = 0.05, kGlobalFitSpacing = 0.04;
// Limb ICP model points, metres apart along and around a segment.
constexpr double kLimbPointSpacing = 0.025;
// The torso's direction count uses a slimmer radius than the torso's, so arms beside it do not pull
// it; the limbs' search leaves out voxels within a slightly slimmer torso too.
constexpr double kTorsoSearchSlim = 0.75, kTorsoClaimSlim = 0.9;
// The input-fault checks apply once this many frames' voxel counts are known.
constexpr std::size_t kMinRecentCounts = 10;
// Voxel counts kept for the fault check's median.
constexpr std::size_t kRecentCounts = 30;

Eigen::Vector3d transformPoint(const Eigen::Matrix4f& T, const Eigen::Vector3d& x) {
  return (T.topLeftCorner<3, 3>().cast<double>() * x + T.block<3, 1>(0, 3).cast<double>());
}

// Rotation taking frame (a1, b1) to frame (a2, b2): both pairs orthonormalised.
Eigen::Matrix3d frameRotation(const Eigen::Vector3d& a1, const Eigen::Vector3d& b1,
                              const Eigen::Vector3d& a2, const Eigen::Vector3d& b2) {
  auto frame = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    Eigen::Matrix3d m;
    m.col(0) = a.normalized();
    m.col(1) = (b - b.dot(m.col(0)) * m.col(0)).normalized();
    m.col(2) = m.col(0).cross(m.col(1));
    return m;
  };
  return frame(a2, b2) * frame(a1, b1).transpose();
}

}  // namespace

LabelledCloud::Ptr partPoints(const BodyModel& model, const Skeleton& pose, BodyPart part,
                              double spacing) {
  LabelledCloud::Ptr cloud(new LabelledCloud);
  Eigen::Vector3d a, b;
  model.axis(part, pose, a, b);
  const Eigen::Vector3d d = b - a;
  const double len = d.norm();
  const Eigen::Vector3d u = len > 1e-9 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d v = u.unitOrthogonal(), w = u.cross(v);
  const double r = model.cylinder(part).radius;
  if (!std::isfinite(len) || len > kMaxSegmentLength || !std::isfinite(r)) return cloud;
  const int rings = std::max(2, static_cast<int>(std::ceil(len / spacing)) + 1);
  for (int i = 0; i < rings; ++i) {
    const Eigen::Vector3d c = a + d * (static_cast<double>(i) / (rings - 1));
    auto add = [&](const Eigen::Vector3d& p) {
      cloud->push_back(VoxelPoint(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                  static_cast<float>(p.z()),
                                  static_cast<std::uint32_t>(idx(part))));
    };
    add(c);
    for (double rr : {0.5 * r, r}) {
      const int around = std::max(6, static_cast<int>(std::ceil(2 * M_PI * rr / spacing)));
      for (int k = 0; k < around; ++k) {
        const double t = 2 * M_PI * k / around;
        add(c + rr * (std::cos(t) * v + std::sin(t) * w));
      }
    }
  }
  return cloud;
}

void HierarchicalTracker::reset(const Skeleton& pose, const BodyModel& model, bool same_subject) {
  pose_ = previous_ = pose;
  model_ = model;
  model_.cylinder(BodyPart::Torso).distal_extension = options_.torso_extension;
  if (!same_subject || !subject_.started()) {
    subject_ = SubjectModel(options_.subject);
    subject_counter_ = 0;
  }
  head_to_neck_ = (pose[Joint::Head] - pose[Joint::Neck]).norm();
  torso_length_ = (pose[Joint::Pelvis] - pose[Joint::Neck]).norm();
  left_ = torsoLeft(pose);
  facing_evidence_ = 0;
  initialised_ = true;
  consecutive_faults_ = 0;
  recent_counts_.clear();
}

unsigned missingLimbs(const DistanceField& field, const Skeleton& pose, double reach) {
  unsigned missing = 0;
  for (int i = 0; i < 4; ++i) {
    const LimbChain& ch = kLimbChains[i];
    int near = 0, n = 0;
    // The outer half of the upper segment and the whole lower one (the inner half is by the torso).
    for (int k = 0; k <= 10; ++k, ++n) {
      const double t = 0.5 + 0.05 * k;
      near += field.distance(pose[ch.a] + t * (pose[ch.b] - pose[ch.a])) <= reach;
    }
    for (int k = 0; k <= 10; ++k, ++n)
      near += field.distance(pose[ch.b] + 0.1 * k * (pose[ch.c] - pose[ch.b])) <= reach;
    if (near < kMinLimbSamplesNear * n) missing |= 1u << i;
  }
  return missing;
}

double bodyCover(const DistanceField& field, const std::vector<ModelPoint>& surface, double reach) {
  int covered = 0;
  for (const ModelPoint& m : surface) covered += field.distance(m.position) <= reach;
  return surface.empty() ? 0.0 : static_cast<double>(covered) / surface.size();
}

double bodyCover(const DistanceField& field, const BodyModel& model, const Skeleton& pose,
                 double reach) {
  return bodyCover(field, model.sampleSurface(pose, kSupportSpacing), reach);
}

bool HierarchicalTracker::faultChecksApply() const {
  return recent_counts_.size() >= kMinRecentCounts && consecutive_faults_ < options_.fault_frames;
}

std::string HierarchicalTracker::countFault(std::size_t count) const {
  if (!faultChecksApply()) return {};
  std::vector<int> sorted(recent_counts_.begin(), recent_counts_.end());
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2], ratio = count / median;
  if (ratio >= options_.fault_ratio && ratio <= 1.0 / options_.fault_ratio) return {};
  return std::to_string(count) + " voxels against a recent median of " +
         std::to_string(static_cast<int>(median));
}

void HierarchicalTracker::searchChain(const LimbChain& chain,
                                      std::vector<Eigen::Vector3f>& free_voxels,
                                      Skeleton& pose) const {
  if (options_.search_samples <= 0) return;
  const auto [a, b, c, upper, lower] = chain;
  // Upper segment about its proximal joint; the rest of the chain turns with it.
  const Eigen::Vector3d d1 = pose[b] - pose[a];
  const SegmentSearch s1 =
      searchSegmentDirection(free_voxels, pose[a], d1, d1.norm(), model_.cylinder(upper).radius,
                             options_.search_angle, options_.search_samples);
  const Eigen::Matrix3d R1 =
      Eigen::Quaterniond::FromTwoVectors(d1, s1.direction).toRotationMatrix();
  pose.set(b, pose[a] + R1 * d1);
  pose.set(c, pose[a] + R1 * (pose[c] - pose[a]));
  // Lower segment: over the voxels the upper segment does not explain.
  std::vector<Eigen::Vector3f> rest;
  rest.reserve(free_voxels.size());
  const double r_upper = model_.cylinder(upper).radius;
  const Eigen::Vector3d u = (pose[b] - pose[a]).normalized();
  const double upper_length = (pose[b] - pose[a]).norm();
  for (const auto& p : free_voxels) {
    const Eigen::Vector3d x = p.cast<double>();
    const double t = (x - pose[a]).dot(u);
    if (t > 0 && t < upper_length - r_upper && (x - pose[a] - t * u).norm() < r_upper) continue;
    rest.push_back(p);
  }
  const Eigen::Vector3d d2 = pose[c] - pose[b];
  const SegmentSearch s2 =
      searchSegmentDirection(rest, pose[b], d2, d2.norm(), model_.cylinder(lower).radius,
                             options_.search_angle, options_.search_samples);
  pose.set(c, pose[b] + s2.direction * d2.norm());
  // The voxels this chain now explains are not for the chains after it.
  std::vector<Eigen::Vector3f> left_over;
  left_over.reserve(free_voxels.size());
  const PartSolid upper_solid = model_.solid(upper, pose), lower_solid = model_.solid(lower, pose);
  for (const auto& p : free_voxels) {
    const Eigen::Vector3d x = p.cast<double>();
    if (upper_solid.distance(x) <= 0.5 * upper_solid.radius) continue;
    if (lower_solid.distance(x) <= 0.5 * lower_solid.radius) continue;
    left_over.push_back(p);
  }
  free_voxels.swap(left_over);
}

void HierarchicalTracker::fitChain(const LimbChain& chain, const VoxelLattice& voxels,
                                   Skeleton& pose) const {
  const auto [a, b, c, upper, lower] = chain;
  const double spacing = kLimbPointSpacing;
  // Pairs with the chain's own voxels and the torso's; those with the wrong part are rejected, not
  // pulled to.
  const LimbTarget target{voxels, 1u << idx(upper) | 1u << idx(lower) | 1u << idx(BodyPart::Torso)};
  // Upper segment about its proximal joint; the child and grandchild follow: x = R x + T.
  LimbFit fit = fitLimbSegment(partPoints(model_, pose, upper, spacing), target,
                               pose[a].cast<float>(), options_.limb);
  if (fit.ok) {
    pose.set(b, transformPoint(fit.transform, pose[b]));
    pose.set(c, transformPoint(fit.transform, pose[c]));
  }
  fit = fitLimbSegment(partPoints(model_, pose, lower, spacing), target, pose[b].cast<float>(),
                       options_.limb);
  if (fit.ok) pose.set(c, transformPoint(fit.transform, pose[c]));
}

TrackResult HierarchicalTracker::track(const LabelledCloud& cloud, const VoxelGrid& grid,
                                       const std::vector<Ray>& rays) {
  const double voxel_size = grid.voxelSize();
  TrackResult r;
  if (!initialised_) {
    r.note = "not initialised";
    return r;
  }
  // Voxel sets: interior dropped; middle (+ surface) for tracking; surface for the global fit.
  std::vector<Eigen::Vector3f> all_voxels, body, tracking,
      surface;  // all_voxels: for the distance field
  all_voxels.reserve(cloud.size());
  for (const VoxelPoint& v : cloud) {
    const Eigen::Vector3f p(v.x, v.y, v.z);
    all_voxels.push_back(p);
    const auto c = static_cast<VoxelClass>(v.voxel_class);
    if (c == VoxelClass::Interior) continue;
    body.push_back(p);
    if (c == VoxelClass::Surface || c == VoxelClass::Unclassified) surface.push_back(p);
    if (c != VoxelClass::Surface || options_.surface_for_limbs) tracking.push_back(p);
  }
  for (const Eigen::Vector3d& p : pose_.position)
    if (!p.allFinite()) {
      r.note = "tracker state is not finite";
      initialised_ = false;
      return r;
    }
  if (body.size() < 50) {
    r.note = "no subject in view (" + std::to_string(body.size()) + " voxels)";
    return r;
  }
  // An input fault (silhouettes corrupted, half the subject lost): the voxel count far from its
  // recent median. The frame is skipped and the state kept, for up to `fault_frames` frames in a
  // row; a change that lasts longer is the subject's own (crouching, partly out of the volume).
  if (const std::string fault = countFault(body.size()); !fault.empty()) {
    ++consecutive_faults_;
    r.note = "input fault: " + fault + "; frame skipped";
    return r;
  }
  // The extremities for the fit's seeds, found while the hierarchy below runs (on another thread
  // when the run has one: core/parallel.h).
  BodyDetection detection;
  BackgroundTask detect([&] {
    if (!options_.articulated_fit || !options_.detection_seeds) return;
    ExtremityOptions o;
    o.volume = options_.articulated.volume;
    o.coarsen = options_.seed_coarsen;
    detection = detectExtremities(cloud, grid, o);
  });
  const DistanceField field(all_voxels, grid);

  // Step 1 of 4.3 (the prediction), used by every level below.
  // Constant velocity moves the whole body by the root's last displacement, keeping bone lengths.
  Skeleton pred = pose_;
  if (options_.constant_velocity) {
    const Eigen::Vector3d v = pose_[Joint::Pelvis] - previous_[Joint::Pelvis];
    if (v.allFinite())
      for (int j = 0; j < kNumJoints; ++j) pred.position[j] += v;
  }

  // 4.1 Head and neck.
  const HeadFit head =
      fitHead(body, voxel_size, pred[Joint::Head], pred[Joint::Neck],
              model_.cylinder(BodyPart::Head).radius, head_to_neck_, options_.head);
  if (!head.ok) {
    r.note = "head not found";
    return r;
  }
  Skeleton pose = pred;
  // 4.2 Torso direction, root, and the torso frame that carries shoulders, hips and limbs.
  // The direction count uses a slimmer radius than the torso's, so arms beside it do not pull it.
  const TorsoFit torso =
      fitTorso(body, head.neck, pred[Joint::Neck], pred[Joint::Pelvis], left_, torso_length_,
               kTorsoSearchSlim * model_.cylinder(BodyPart::Torso).radius, options_.torso);
  if (!torso.ok) {
    r.note = "torso not found";
    return r;
  }
  const Eigen::Vector3d old_axis = (pred[Joint::Pelvis] - pred[Joint::Neck]).normalized();
  const Eigen::Matrix3d R = frameRotation(old_axis, left_, torso.direction, torso.left);
  const Eigen::Vector3d old_neck = pred[Joint::Neck];
  for (int j = 0; j < kNumJoints; ++j)
    pose.position[j] = head.neck + R * (pred.position[j] - old_neck);
  pose.set(Joint::Neck, head.neck);
  pose.set(Joint::Head, head.head);
  pose.set(Joint::Pelvis, torso.root);
  // Hips: symmetric about the root.
  const Eigen::Vector3d hip_offset = 0.5 * (pose[Joint::LHip] - pose[Joint::RHip]);
  pose.set(Joint::LHip, torso.root + hip_offset);
  pose.set(Joint::RHip, torso.root - hip_offset);

  // Step 1, refined: a direction-set search per limb segment over the voxels the torso and head do
  // not explain, so that fast limbs start the ICP near their voxels.
  {
    std::vector<Eigen::Vector3f> free_voxels;  // shrinks as each chain claims its voxels
    const double torso_r = kTorsoClaimSlim * model_.cylinder(BodyPart::Torso).radius,
                 head_r = model_.cylinder(BodyPart::Head).radius;
    const PartSolid torso_solid = model_.solid(BodyPart::Torso, pose);
    for (const auto& p : tracking) {
      const Eigen::Vector3d x = p.cast<double>();
      if (torso_solid.distance(x) <= 0 &&
          (x - pose[Joint::Pelvis] -
           (x - pose[Joint::Pelvis]).dot(torso.direction) * torso.direction)
                  .norm() < torso_r)
        continue;
      if ((x - pose[Joint::Head]).norm() < head_r) continue;
      free_voxels.push_back(p);
    }
    // Arms first, then legs (kLimbChains' order): each chain claims its voxels for itself.
    for (const LimbChain& chain : kLimbChains) searchChain(chain, free_voxels, pose);
    applyJointLimits(pose, left_);
  }

  // 4.3 Step 2: label the tracking voxels by Eq. (5).
  const std::vector<std::uint8_t> labels =
      labelVoxels(tracking, model_, pose, options_.labelling, voxel_size);
  LabelledCloud::Ptr target(new LabelledCloud);
  target->reserve(tracking.size());
  for (std::size_t i = 0; i < tracking.size(); ++i)
    if (labels[i])
      target->push_back(VoxelPoint(tracking[i].x(), tracking[i].y(), tracking[i].z(), labels[i]));
  r.labelled = *target;

  // Step 3: bottom-up constrained ICP, limb by limb.
  if (options_.limb_icp) {
    const VoxelLattice lattice(target, grid, options_.limb.max_distance);
    for (const LimbChain& chain : kLimbChains) fitChain(chain, lattice, pose);
    applyJointLimits(pose, left_);
  }

  // Ours: every segment adjusted together against the voxels, both ways (articulated_fit.h), from
  // two starts: the hierarchical pose above and the plain prediction. The lower cost wins: the
  // hierarchy's searches find fast limbs, the prediction survives the frames where a step of the
  // hierarchy goes wrong (a head or torso fit pulled aside, a limb sent into the wrong voxels).
  // A limb with no voxels near where it is predicted (lost from the silhouettes, cut off by the
  // volume's edge) is held still relative to the torso rather than sent after whatever voxels are
  // nearest, from which it would not come back.
  bool refitted = false;
  if (options_.articulated_fit) {
    ArticulatedFitOptions fit_options = options_.articulated;
    fit_options.held_chains = missingLimbs(field, pred);
    for (int i = 0; i < 4; ++i)
      if (fit_options.held_chains >> i & 1u) {
        const LimbChain& ch = kLimbChains[i];
        pose.set(ch.b, pose[ch.a] + (pred[ch.b] - pred[ch.a]));
        pose.set(ch.c, pose[ch.a] + (pred[ch.c] - pred[ch.a]));
        r.note += std::string(r.note.empty() ? "" : "; ") + jointName(ch.c) +
                  " limb held (no voxels near it)";
      }
    // Each start fitted; the lowest cost wins. A held limb stays held in the detection's seeds
    // too: a limb reaching for an extremity of the rest of the body would fold into it.
    std::vector<Skeleton> starts = {pose, pred};
    detect.wait();
    for (const Skeleton& s : detectionSeeds(detection, pose, fit_options.held_chains))
      starts.push_back(s);
    if (options_.hanging_start) starts.push_back(hangingArms(pose, fit_options.held_chains));
    std::vector<double> costs(starts.size());
    parallelFor(static_cast<int>(starts.size()), [&](int k) {
      const ArticulatedFit f = fitArticulated(body, field, model_, starts[k], fit_options, rays);
      costs[k] = f.cost_after;
    });
    pose = starts[std::min_element(costs.begin(), costs.end()) - costs.begin()];
    // The same body facing the other way: its left and right swapped, with the model's, so that
    // only the cost's hinge term (knees and elbows bent the wrong way) tells the two apart. Its
    // difference is summed over the frames: a faint wrong reading on one frame cannot outweigh
    // what the bent joints of earlier frames showed.
    Eigen::Vector3d limits_left = left_;
    if (options_.facing_start) {
      const Skeleton turned = mirrored(pose);
      facing_evidence_ += hingeCost(turned, fit_options) - hingeCost(pose, fit_options);
      if (facing_evidence_ < 0) {
        facing_evidence_ = -facing_evidence_;
        pose = turned;
        model_ = model_.mirrored();
        limits_left = torsoLeft(pose);
        r.note += std::string(r.note.empty() ? "" : "; ") + "turned round (left and right swapped)";
      }
    }
    applyJointLimits(pose, limits_left);
    refitted = true;
  }

  // Step 4: the global fit on the surface voxels (Eq. 6).
  if (options_.global_fit && surface.size() > 50) {
    std::vector<Eigen::Vector3f> model_points;
    for (const ModelPoint& p : model_.sampleSurface(pose, kGlobalFitSpacing))
      model_points.push_back(p.position.cast<float>());
    const GlobalFit g = globalFit(model_points, surface);
    if (g.applied)
      for (int j = 0; j < kNumJoints; ++j)
        pose.position[j] = transformPoint(g.transform, pose.position[j]);
  }

  // Fitness: how much of the subject the model explains (each voxel against the part it was
  // labelled with; unlabelled voxels count as unexplained).
  double sum = 0;
  int explained = 0;
  const std::array<PartSolid, kNumParts> solids = model_.solids(pose);
  for (const VoxelPoint& v : *target) {
    const double d =
        solids[idx(static_cast<BodyPart>(v.label)) - 1].distance(Eigen::Vector3d(v.x, v.y, v.z));
    sum += d;
    explained += d <= options_.explained_distance;
  }
  const double voxels_explained =
      tracking.empty() ? 0.0 : static_cast<double>(explained) / tracking.size();
  // ... and how much of the model the voxels support: a model drifted into empty space is lost
  // however well the few voxels near it fit.
  const VoxelIndex occupied(body, grid);
  const std::vector<ModelPoint> surface_samples =
      model_.sampleSurface(pose, kSupportSpacing);  // also for the cover below
  int supported = 0;
  const double reach = options_.explained_distance;
  for (const ModelPoint& m : surface_samples) {
    bool near = false;
    // The point and six points one explained-distance away along the axes.
    for (int k = 0; k < 7 && !near; ++k) {
      Eigen::Vector3d q = m.position;
      if (k > 0) q[(k - 1) / 2] += (k % 2 ? 1 : -1) * reach;
      near = occupied.voxelAt(q) >= 0;
    }
    supported += near;
  }
  const double model_supported =
      surface_samples.empty() ? 0.0 : static_cast<double>(supported) / surface_samples.size();
  r.fitness = std::min(voxels_explained, model_supported);
  r.residual = target->empty() ? 0.0 : sum / target->size();

  // The second input-fault check, on the fitted body: with part of the subject gone from the
  // silhouettes (and false blobs making up the count) even the best fit leaves much of the body
  // where there are no voxels. Skipped and the state kept, as above.
  const double cover = bodyCover(field, surface_samples, options_.fault_reach);
  if (faultChecksApply() && cover < options_.fault_cover) {
    ++consecutive_faults_;
    char text[128];
    std::snprintf(
        text, sizeof text,
        "input fault: voxels cover %.0f%% of the fitted body (under %.0f%%); frame skipped",
        100 * cover, 100 * options_.fault_cover);
    r.note = text;
    r.ok = false;
    return r;
  }
  r.after_faults = consecutive_faults_;
  // A change that outlasted `fault_frames` is the subject's own (coming into the volume,
  // crouching): the recent counts start again from it. Kept, the old median would turn back every
  // frame after this one for another `fault_frames`.
  if (consecutive_faults_ >= options_.fault_frames) recent_counts_.clear();
  consecutive_faults_ = 0;
  recent_counts_.push_back(static_cast<int>(body.size()));
  if (recent_counts_.size() > kRecentCounts) recent_counts_.pop_front();

  // The subject's dimensions, refined on this frame (subject_model.h); the pose takes them.
  if (options_.subject_model && r.fitness >= options_.subject_fitness &&
      ++subject_counter_ >= subjectInterval()) {
    subject_counter_ = 0;
    if (subject_.observe(body, field, options_.articulated, rays, pose, model_)) {
      head_to_neck_ = (pose[Joint::Head] - pose[Joint::Neck]).norm();
      torso_length_ = (pose[Joint::Pelvis] - pose[Joint::Neck]).norm();
    }
  }

  previous_ = pose_;
  pose_ = pose;
  left_ = refitted ? torsoLeft(pose) : torso.left;
  r.pose = pose;
  r.ok = true;
  return r;
}

void HierarchicalTracker::save(StateWriter& out) const {
  out.flag(initialised_)
      .skeleton(pose_)
      .skeleton(previous_)
      .model(model_)
      .vector3(left_)
      .real(head_to_neck_)
      .real(torso_length_);
  out.integer(consecutive_faults_).integer(static_cast<long long>(recent_counts_.size()));
  for (int n : recent_counts_) out.integer(n);
  subject_.save(out);
  out.integer(subject_counter_).real(facing_evidence_);
}

void HierarchicalTracker::restore(StateReader& in) {
  initialised_ = in.flag();
  pose_ = in.skeleton();
  previous_ = in.skeleton();
  model_ = in.model();
  left_ = in.vector3();
  head_to_neck_ = in.real();
  torso_length_ = in.real();
  consecutive_faults_ = static_cast<int>(in.integer());
  recent_counts_.clear();
  for (long long k = in.integer(); k > 0; --k)
    recent_counts_.push_back(static_cast<int>(in.integer()));
  subject_ = SubjectModel(options_.subject);
  subject_.restore(in);
  subject_counter_ = static_cast<int>(in.integer());
  facing_evidence_ = in.real();
}

}  // namespace voxcap

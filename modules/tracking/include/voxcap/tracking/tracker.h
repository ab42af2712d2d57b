#pragma once
// The hierarchical tracker of paper Sec. 4, one frame at a time:
//   voxel sets  - interior voxels dropped; middle voxels (and, by option, surface voxels) for
//                 tracking; surface voxels for the global fit;
//   4.1 head    - spherical-crust fitting, then the neck;
//   4.2 torso   - direction from the sampled direction set, then the root; shoulders and hips move
//                 with the torso;
//   4.3 limbs   - prediction X^t = X^{t-1} (or constant velocity), refined per segment by a
//                 direction-set search (limb_search.h), voxel labelling by Eq. (5),
//                 bottom-up constrained ICP per segment with joint limits, then (ours) a whole-body
//                 articulated fit of model and voxels both ways from several starts (the
//                 hierarchy's pose, the prediction, the detection's seeds: detection_seeds.h), the
//                 lowest cost kept, and the global SVD fit (Eq. 6);
//   subject     - (ours) the subject's bone lengths and radii refined (fitting/subject_model.h);
//   fitness     - the smaller of the fraction of voxels the fitted model explains and the fraction
//                 of the model's surface that voxels support; and the mean voxel-to-model distance.

#include <algorithm>
#include <deque>
#include <string>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/state_codec.h"
#include "voxcap/core/voxel_grid.h"
#include "voxcap/fitting/articulated_fit.h"
#include "voxcap/fitting/subject_model.h"
#include "voxcap/tracking/head_tracker.h"
#include "voxcap/tracking/limb_icp.h"
#include "voxcap/tracking/torso_tracker.h"
#include "voxcap/tracking/voxel_labelling.h"

namespace voxcap {

struct TrackerOptions {
  HeadOptions head;
  TorsoOptions torso;
  LimbFitOptions limb;
  ArticulatedFitOptions articulated;
  LabelMethod labelling = LabelMethod::Mahalanobis;
  bool constant_velocity = false;
  bool limb_icp = true;         // Sec. 4.3 step 3: a constrained ICP per limb segment
  bool articulated_fit = true;  // whole-body refinement after the limbs (articulated_fit.h)
  // More starts for that refinement: the limbs reaching for the frame's detected extremities
  // (detection_seeds.h).
  bool detection_seeds = true;
  // One more start: the arms hanging along the torso (detection_seeds.h, hangingArms).
  bool hanging_start = false;
  // Each frame's winning pose is also scored with its left and right swapped (the same body facing
  // the other way): the hinge cost's difference (articulated_fit.h), summed over the frames
  // tracked, turns the body round when it falls below 0.
  bool facing_start = false;
  int seed_coarsen = 1;     // the seeds' detection on voxels this many times the grid's size
  bool global_fit = false;  // Eq. (6); see track_stage.cpp for why it is off by default
  bool surface_for_limbs =
      true;  // track limbs on middle + surface voxels (thin limbs are mostly surface)
  double explained_distance = 0.03;  // a voxel this close to the model counts as explained, metres
  // How far below the pelvis joint the torso's solid reaches, metres (ours): the buttocks and the
  // hips' width, which the thighs' cylinders leave unexplained and a hanging forearm beside them
  // would otherwise be fitted into. 0: the paper's torso, which ends at the pelvis.
  double torso_extension = 0.0;
  int search_samples = 120;  // directions per limb segment in the direction-set search (0: off)
  double fault_ratio = 0.6;  // a frame with under 0.6x or over 1/0.6x the recent median voxel count
                             // is an input fault,
  int fault_frames = 15;     // ... skipped, for at most this many frames in a row
  double fault_cover = 0.8;  // ... and so is one whose fitted body is under 80% covered (bodyCover)
  double fault_reach = 0.08;  // metres: a model surface point this close to a voxel is covered
  double search_angle = 0.8;  // radians around the predicted direction
  // The subject's dimensions fitted over the tracked frames (subject_model.h): on every
  // `subject_every`-th accepted frame whose fitness is at least `subject_fitness`.
  bool subject_model = true;
  SubjectModelOptions subject;
  int subject_every = 4;
  // After every `subject_settle` observations the frames between two double (up to 2^6 times
  // subject_every): the opening seconds fit the subject, the rest refine it at less cost. 0: never.
  int subject_settle = 0;
  double subject_fitness = 0.5;
};

struct TrackResult {
  bool ok = false;
  std::string note;
  Skeleton pose;
  double fitness =
      0.0;  // min(fraction of voxels the model explains, fraction of the model voxels support)
  double residual = 0.0;  // mean voxel-to-model distance, metres
  int after_faults =
      0;  // input-fault frames skipped just before this one (its prediction is that old)
  LabelledCloud labelled;  // tracking voxels with their Eq. (5) part labels
};

class HierarchicalTracker {
 public:
  explicit HierarchicalTracker(const TrackerOptions& options = {}) : options_(options) {}
  // `same_subject`: a re-initialisation of the subject tracked so far, whose dimensions are still
  // being fitted (subject_model.h); false starts the subject model again from `model`.
  void reset(const Skeleton& pose, const BodyModel& model, bool same_subject = false);
  bool initialised() const { return initialised_; }
  const Skeleton& pose() const { return pose_; }
  const BodyModel& model() const { return model_; }
  const SubjectModel& subject() const { return subject_; }
  const TrackerOptions& options() const { return options_; }
  // `rays`: the frame's silhouette rays, for the articulated fit's silhouette term
  // (silhouette_rays.h; none: the term is off).
  TrackResult track(const LabelledCloud& cloud, const VoxelGrid& grid,
                    const std::vector<Ray>& rays = {});

  // Everything track() carries to the next frame, exactly (for --resume).
  void save(StateWriter& out) const;
  void restore(StateReader& in);

 private:
  // Eligible frames from one subject-model observation to the next (subject_every, subject_settle).
  int subjectInterval() const {
    const int doublings = options_.subject_settle > 0
                              ? std::min(6, subject_.observed() / options_.subject_settle)
                              : 0;
    return options_.subject_every << doublings;
  }
  void searchChain(const LimbChain& chain, std::vector<Eigen::Vector3f>& free_voxels,
                   Skeleton& pose) const;
  void fitChain(const LimbChain& chain, const VoxelLattice& voxels, Skeleton& pose) const;
  // Whether a frame may be called an input fault: at least 10 accepted frames of history and fewer
  // than `fault_frames` faults in a row.
  bool faultChecksApply() const;
  // Why a frame with `count` body voxels is an input fault, or empty when it is not.
  std::string countFault(std::size_t count) const;

  TrackerOptions options_;
  bool initialised_ = false;
  Skeleton pose_, previous_;
  BodyModel model_;
  Eigen::Vector3d left_ = Eigen::Vector3d::UnitY();
  double head_to_neck_ = 0.17, torso_length_ = 0.5;
  std::deque<int> recent_counts_;  // voxel counts of the last accepted frames
  int consecutive_faults_ = 0;
  SubjectModel subject_;
  // The hinge cost of the turned-round poses less the poses' own, summed over the frames tracked
  // (facing_start): the facing turns when it falls below 0.
  double facing_evidence_ = 0;
  int subject_counter_ = 0;  // frames eligible for the subject model since the last observed
};

// Limb chains (bit i: left arm, right arm, left leg, right leg) with fewer than 30% of their axis
// points (outer half of the upper segment, all of the lower) within `reach` of a voxel.
unsigned missingLimbs(const DistanceField& field, const Skeleton& pose, double reach = 0.10);

// The fraction of the model's surface (sampled every 5 cm) within `reach` of a voxel; or of the
// given surface samples.
double bodyCover(const DistanceField& field, const BodyModel& model, const Skeleton& pose,
                 double reach);
double bodyCover(const DistanceField& field, const std::vector<ModelPoint>& surface, double reach);

// Model points of one part as a cloud labelled with the part: the axis and rings at half and full
// radius, so that they match middle and surface voxels alike.
LabelledCloud::Ptr partPoints(const BodyModel& model, const Skeleton& pose, BodyPart part,
                              double spacing);

}  // namespace voxcap

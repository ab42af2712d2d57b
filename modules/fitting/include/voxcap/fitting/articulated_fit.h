#pragma once
// Whole-body articulated refinement (ours, beyond paper Sec. 4.3): after the hierarchical steps,
// every limb segment, the head and the whole body are adjusted together so that the cylinder model
// and the voxels agree both ways:
//   E(theta) = u/N_v sum_v min(d_model(v), a)^2 + w / N_m sum_m min(d_voxels(m), b)^2
// d_model(v): distance from voxel v to the nearest cylinder of the model (0 inside one);
// d_voxels(m): distance from a point m on a cylinder's surface to the nearest voxel (0 on the
// subject), from a DistanceField. The first term pulls the model over unexplained voxels, the
// second pushes it out of empty space (a limb cannot hide inside the torso or drift off the body).
// Voxels farther than `a` from every part (the visual hull's phantom volume) and model points
// farther than `b` from the subject weigh no more. A third term keeps the arms out of the torso:
// both terms above are content with a forearm hidden inside it (inside the voxels, every voxel
// still explained). A fourth holds back the turn about the torso axis, which a round torso does not
// tell. A fifth keeps the legs from crossing (left knee and ankle on the right one's side): side by
// side, two legs fit their voxels swapped as well as not. A sixth keeps knees and elbows from
// bending the wrong way (hinge_weight). A seventh asks the model to cover every camera's
// silhouette:
//   + s / N_r sum_r min(d_model(r), c)^2
// d_model(r): how far the viewing ray r of a silhouette pixel passes outside the model's nearest
// capsule (0 when it crosses one); silhouette_rays.h says why voxels alone are not enough.
// An eighth, given a database of arm poses (arm_prior.h), costs each arm's distance to the nearest
// held pose, capped: where the data rate two arm poses alike, the one people take wins.
// Model points outside the carved volume, where there can be no voxels, are exempt from the
// second term (below the floor too, unless `floor` is set).
// theta: 39 parameters, increments of the root translation, the whole-body rotation about the
// pelvis, the head about the neck, each upper and lower limb segment about its proximal joint
// (bone lengths never change), and each shoulder's slide along the torso (shoulder_slide_weight).
// Solved by Levenberg-Marquardt. The Jacobian is analytic for the voxel, model-sample and ray rows
// (each a point on one part, moved by the turns above it) and by forward differences for the few
// others; a forward-difference Jacobian of every row is kept as an option (analytic_jacobian =
// false), in which a column recomputes only the voxels and rays whose nearest part the parameter
// could change (exact; articulated_fit.cpp).

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/voxel_point.h"
#include "voxcap/fitting/arm_prior.h"
#include "voxcap/fitting/distance_field.h"
#include "voxcap/fitting/silhouette_rays.h"

namespace voxcap {

struct ArticulatedFitOptions {
  int iterations = 4;
  int max_voxels = 800;  // voxels in the first term (an even subsample beyond that)
  // u: the first term's weight. Few cameras carve phantom volume beside the body, which the first
  // term asks the model to explain as much as the body itself: at 1 a limb folds into a phantom
  // wedge in front of the chest that the silhouettes do not need (docs/method.md, "The voxels'
  // weight").
  double voxel_weight = 0.3;
  double voxel_reach =
      0.10;  // a, metres (shorter: a forearm lost from its voxels costs too little)
  double model_reach = 0.10;  // b, metres
  double model_weight = 2.0;  // w
  double spacing = 0.03;      // model surface samples, metres apart
  double penetration =
      0.8;  // an arm's axis may come no closer to the torso's than this many torso radii
  double penetration_weight = 4.0;
  double twist_weight = 0.01;  // cost per radian^2 of turning the whole body about the torso axis
  double crossing_weight =
      4.0;  // cost per metre^2 that a knee or ankle lies across on the other leg's side,
  double crossing_margin = 0.02;  // ... beyond this many metres
  // Knees and elbows bend one way: cost per unit^2 of a shin pointing ahead of its thigh's line,
  // or a hanging forearm behind its upper arm's (the sine of the over-extension, beyond
  // `hinge_margin`; an elbow's weighed by the cosine of its upper arm to straight down). It is what
  // tells a body from the same body facing the other way (its left and right swapped), which every
  // other term rates the same.
  double hinge_weight = 0.0;
  double hinge_margin = 0.05;  // the sine allowed
  // Knees bend in the plane of the hips' forward direction: cost per unit^2 of a shin's share
  // sideways, along the hips' left-right (square to its thigh). The hip's own turn lets a knee bend
  // a little sideways, so there is no margin but a small weight; a round torso turned about its
  // axis does not change the voxel terms, and this is what then turns it back to where its knees
  // bend.
  double knee_plane_weight = 0.0;
  // The arms' pose prior (arm_prior.h): cost per unit^2 of each arm's distance to the nearest pose
  // the prior holds, the distance capped at `arm_prior_reach`. Among poses the voxels and
  // silhouettes rate alike (an arm beside the chest or in the phantom volume before it) the
  // likelier wins; a pose beyond the reach of every held one is not pulled. Null or 0: off.
  std::shared_ptr<const ArmPosePrior> arm_prior;
  double arm_prior_weight = 0.0;
  double arm_prior_reach = 0.3;
  // Each shoulder may slide along the torso's axis, as a raised arm lifts it (the clavicle and
  // scapula turning with the arm), against a spring towards its resting height below the neck:
  // cost per metre^2 of that height's change. 0: the shoulders stay fixed on the torso.
  double shoulder_slide_weight = 0.0;
  double silhouette_weight =
      3.0;  // s (1 and 5 measured worse, docs/method.md); 0 or no rays: the term is off
  double silhouette_reach =
      0.10;  // c, metres: a ray farther than this from the model weighs no more
  // The carved volume, if known: model points outside it are not asked to lie near voxels (a hand
  // reaching past the volume's edge has none).
  Box3d volume;
  // The floor (the volume's bottom) is no edge of what the cameras see but a known empty half
  // space: with this set, model points below it are asked to lie near voxels like any other, so a
  // leg cannot sink through it to explain a foot or a floor shadow (the initial fit, body_fit.h;
  // tracking's track.hierarchical.floor, docs/method.md).
  bool floor = false;
  // The Jacobian: analytic (the voxel, model-sample and ray rows from their points' gradients), or
  // by forward differences (every column recomputed; kept to check the analytic one against).
  bool analytic_jacobian = true;
  // Limb chains held still relative to the torso (bit i: kLimbChains[i] of body_model.h),
  // for limbs whose voxels are missing this frame.
  unsigned held_chains = 0;
};

struct ArticulatedFit {
  bool applied = false;
  // E, metres^2, before and after the fit; cost_after is cost_before when no step was taken.
  double cost_before = 0.0, cost_after = 0.0;
  int iterations = 0;
};

// A cloud's voxel centres as the fit takes them: all of them (for the DistanceField) and the
// non-interior ones (the first term's voxels).
struct FitVoxels {
  std::vector<Eigen::Vector3f> all, boundary;
};
FitVoxels fitVoxels(const LabelledCloud& cloud);

// Refines `pose` in place; `voxels` are the subject's (non-interior) voxels, `field` the distance
// to all of them.
ArticulatedFit fitArticulated(const std::vector<Eigen::Vector3f>& voxels,
                              const DistanceField& field, const BodyModel& model, Skeleton& pose,
                              const ArticulatedFitOptions& options = {},
                              const std::vector<Ray>& rays = {});

// The hinge term of E at `pose` (hinge_weight; 0 when it is off): it alone differs between a pose
// and the same pose mirrored (core/skeleton.h) on a model mirrored with it.
double hingeCost(const Skeleton& pose, const ArticulatedFitOptions& options);

// E at `pose`, unchanged: what fitArticulated's cost_after would read there.
double articulatedCost(const std::vector<Eigen::Vector3f>& voxels, const DistanceField& field,
                       const BodyModel& model, const Skeleton& pose,
                       const ArticulatedFitOptions& options = {},
                       const std::vector<Ray>& rays = {});

}  // namespace voxcap

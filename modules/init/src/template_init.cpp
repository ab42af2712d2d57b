#include "voxcap/init/template_init.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "voxcap/core/principal_axis.h"
#include "voxcap/fitting/articulated_fit.h"
#include "voxcap/fitting/distance_field.h"
#include "voxcap/init/sides.h"
#include "voxcap/motion/procedural_motion.h"

namespace voxcap {
namespace {

Eigen::Vector2d centroidXY(const std::vector<Eigen::Vector3f>& pts) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : pts) c += p.head<2>().cast<double>();
  return pts.empty() ? c : Eigen::Vector2d(c / pts.size());
}

// The soles' way decides the facing only within 45 degrees of the facings' line.
const double kMinSolesCos = std::cos(M_PI / 4);

// Bands of the voxels, fractions of the height: the torso's, for where the template stands, and
// the shoulders', for which way is left-right.
constexpr double kCentreBandLo = 0.45, kCentreBandHi = 0.75;
constexpr double kShoulderBandLo = 0.72, kShoulderBandHi = 0.80;
// The template's start: arms a little out and bent, legs a little apart (radians).
constexpr double kStartShoulderAbduction = 0.15, kStartElbowBend = 0.2, kStartHipAbduction = 0.05;
// A foot's voxels lie within this many metres of its fitted ankle, seen from above.
constexpr double kFootReach = 0.2;
// The two facings' toes must differ by this many metres for the feet to tell which is right.
constexpr double kMinToesDifference = 0.03;

}  // namespace

TemplateInit initFromTemplate(const LabelledCloud& cloud, const VoxelGrid& grid, double height,
                              const std::vector<Ray>& rays, const Box3d& volume) {
  TemplateInit out;
  // On the whole cloud, phantom islands included, unlike fitBodyToVoxels: on the largest component
  // alone, tracking from the template did worse (docs/method.md, "Standing template").
  const auto [all, boundary] = fitVoxels(cloud);
  double top = -1e9;
  for (const auto& p : all) top = std::max(top, static_cast<double>(p.z()));
  if (boundary.size() < 200) {
    out.reason = "too few voxels (" + std::to_string(boundary.size()) + ")";
    return out;
  }
  const double H = height > 0 ? height : top + 0.5 * grid.voxelSize();
  if (H < 1.0 || H > 2.4) {
    out.reason = "implausible subject height " + std::to_string(H) + " m";
    return out;
  }
  auto band = [&](double lo, double hi) {
    std::vector<Eigen::Vector3f> pts;
    for (const auto& p : all)
      if (p.z() >= lo * H && p.z() < hi * H) pts.push_back(p);
    return pts;
  };
  const Eigen::Vector2d centre = centroidXY(band(kCentreBandLo, kCentreBandHi));
  // Left-right: the widest horizontal direction of the shoulder band. Not across the feet, as the
  // initial pose has it (init/sides.h): here that made tracking worse (docs/method.md).
  const std::vector<Eigen::Vector3f> shoulders = band(kShoulderBandLo, kShoulderBandHi);
  if (shoulders.size() < 20) {
    out.reason = "no shoulder band";
    return out;
  }
  std::vector<Eigen::Vector2d> band_xy;
  for (const auto& p : shoulders) band_xy.push_back(p.head<2>().cast<double>());
  const Eigen::Vector2d across = principalAxis(band_xy).axis;
  const Eigen::Vector2d forward(-across.y(), across.x());

  // Both facings fitted; the feet then tell which is right: the voxels of each foot (the lowest 6%
  // of the height, within 20 cm of the fitted ankle) lie ahead of its ankle. The fit's cost decides
  // only when the feet do not tell.
  const DistanceField field(all, grid);
  const BodyDimensions dims = BodyDimensions::fromHeight(H);
  const std::vector<Eigen::Vector3f> lowest = band(-1.0, 0.06);
  struct Candidate {
    Skeleton pose;
    BodyModel model;
    double cost = 1e18, toes = 0;
    Eigen::Vector2d ahead =
        Eigen::Vector2d::Zero();  // the fitted pose's forward (torsoForward, level)
  };
  std::vector<Candidate> candidates;
  for (const Eigen::Vector2d& f : {forward, Eigen::Vector2d(-forward)}) {
    KinematicPose kp;
    kp.pelvis = Eigen::Vector3d(centre.x(), centre.y(), dims.pelvis_height);
    kp.heading = std::atan2(f.y(), f.x());
    for (int i = 0; i < 2; ++i)
      kp.shoulder_abd[i] = kStartShoulderAbduction, kp.elbow[i] = kStartElbowBend,
      kp.hip_abd[i] = kStartHipAbduction;
    Candidate c;
    c.pose = forwardKinematics(dims, kp);
    c.model = BodyModel::fromSkeleton(c.pose);
    ArticulatedFitOptions o;
    o.iterations = 20;
    o.max_voxels = 3000;
    o.volume = volume;
    const ArticulatedFit fit = fitArticulated(boundary, field, c.model, c.pose, o, rays);
    if (!fit.applied) continue;
    c.cost = fit.cost_after;
    c.ahead = torsoForward(c.pose).head<2>().normalized();
    const Eigen::Vector2d& ahead = c.ahead;
    for (Joint ankle : {Joint::LAnkle, Joint::RAnkle}) {
      const Eigen::Vector2d a = c.pose[ankle].head<2>();
      std::vector<Eigen::Vector3f> foot;
      for (const auto& p : lowest)
        if ((p.head<2>().cast<double>() - a).norm() < kFootReach) foot.push_back(p);
      if (foot.size() > 3) c.toes += (centroidXY(foot) - a).dot(ahead);
    }
    // ... and knees bend backwards: a shank ahead of its thigh's line says the facing is wrong.
    for (const auto& [hip, knee, ankle] :
         {std::make_tuple(Joint::LHip, Joint::LKnee, Joint::LAnkle),
          std::make_tuple(Joint::RHip, Joint::RKnee, Joint::RAnkle)}) {
      const Eigen::Vector3d thigh = (c.pose[knee] - c.pose[hip]).normalized(),
                            shank = c.pose[ankle] - c.pose[knee];
      c.toes -= (shank - shank.dot(thigh) * thigh).head<2>().dot(ahead);
    }
    candidates.push_back(c);
  }
  // First the way the feet's soles point (feetPointing, sides.h), where it lies within 45 degrees
  // of the two facings' line: the fitted feet and knees read the toe from the foot's centroid,
  // which a standing subject's feet leave ambiguous; a soles' axis far from both facings is passed
  // over (docs/method.md, "Standing template").
  const std::optional<Eigen::Vector3d> soles_point = feetPointing(cloud, grid, H);
  auto soles = [&](const Candidate& c) {
    return c.ahead.dot(soles_point->head<2>());
  };  // along its forward
  if (candidates.size() == 2 && soles_point && std::abs(soles(candidates[0])) >= kMinSolesCos) {
    const int pick = soles(candidates[0]) >= soles(candidates[1]) ? 0 : 1;
    out.ok = true;
    out.pose = candidates[pick].pose;
    out.model = candidates[pick].model;
    out.reason = "facing from the soles";
  } else if (candidates.size() == 2) {
    const bool feet_tell = std::abs(candidates[0].toes - candidates[1].toes) > kMinToesDifference;
    const int pick = feet_tell ? (candidates[0].toes > candidates[1].toes ? 0 : 1)
                               : (candidates[0].cost <= candidates[1].cost ? 0 : 1);
    out.ok = true;
    out.pose = candidates[pick].pose;
    out.model = candidates[pick].model;
    out.reason = feet_tell ? "facing from the feet and knees"
                           : "facing by the lower fit cost (feet and knees did not tell)";
  } else if (candidates.size() == 1) {
    out.ok = true;
    out.pose = candidates[0].pose;
    out.model = candidates[0].model;
    out.reason = "one facing fitted";
  }
  if (!out.ok) out.reason = "the template did not fit the voxels";
  return out;
}

}  // namespace voxcap

// The articulated fit (modules/fitting): the distance field of a voxel set, and the whole-body fit
// of the cylinder model, on voxels made from the model itself (the truth is the pose they were made
// at).
#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <tuple>
#include <unordered_set>

#include "poses.h"
#include "scene.h"
#include "voxcap/core/voxel_index.h"
#include "voxcap/eval/pose_error.h"
#include "voxcap/fitting/articulated_fit.h"
#include "voxcap/fitting/distance_field.h"
#include "voxcap/fitting/silhouette_rays.h"
#include "voxcap/motion/procedural_motion.h"

using namespace voxcap;

namespace {

using test::solidCylinder;

}  // namespace

TEST_CASE(
    "the distance field is the exact Euclidean distance to the nearest voxel, less half a voxel",
    "[tracking]") {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> cell(-10, 10);
  std::vector<Eigen::Vector3f> voxels;
  for (int i = 0; i < 40; ++i)
    voxels.emplace_back(0.02f * cell(rng) + 0.01f, 0.02f * cell(rng) + 0.01f,
                        0.02f * cell(rng) + 0.01f);
  // A far bound past every distance sampled, and the default one (0.16 m), under which the
  // transform is truncated.
  const double far = GENERATE(0.3, 0.16);
  CAPTURE(far);
  const DistanceField field(voxels, test::gridOf(voxels), far);
  auto nearest = [&](const Eigen::Vector3d& x) {
    double best = 1e9;
    for (const auto& v : voxels) best = std::min(best, (x - v.cast<double>()).norm());
    return best;
  };
  auto expected = [&](const Eigen::Vector3d& x) { return std::clamp(nearest(x) - 0.01, 0.0, far); };
  // At cell centres the transform is exact; between them it interpolates a 1-Lipschitz function.
  std::uniform_real_distribution<double> u(-0.35, 0.35);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d centre(0.02 * cell(rng) + 0.01, 0.02 * cell(rng) + 0.01,
                                 0.02 * cell(rng) + 0.01);
    CHECK(field.distance(centre) == Approx(expected(centre)).margin(1e-5));
    const Eigen::Vector3d x(u(rng), u(rng), u(rng));
    CHECK(std::abs(field.distance(x) - expected(x)) < 0.02);
  }
  for (const auto& v : voxels) CHECK(field.distance(v.cast<double>()) == Approx(0.0).margin(1e-6));
}

namespace {

Skeleton walkFrame(int f) { return builtinMotion("walk", 60, 60).frames[f]; }

// Each camera's silhouette of 2 cm voxels: a disc per voxel, its projected size.
std::vector<cv::Mat> voxelMasks(const Rig& rig, const std::vector<Eigen::Vector3f>& voxels) {
  std::vector<cv::Mat> masks;
  for (const Camera& cam : rig.cameras) {
    cv::Mat m = cv::Mat::zeros(cam.height, cam.width, CV_8UC1);
    for (const auto& v : voxels)
      if (const auto px = cam.project(v.cast<double>()); px && cam.inImage(*px))
        cv::circle(m, cv::Point(static_cast<int>(px->x()), static_cast<int>(px->y())),
                   static_cast<int>(
                       std::ceil(0.6 * cam.K(0, 0) * 0.02 / cam.toCamera(v.cast<double>()).z())),
                   255, cv::FILLED);
    masks.push_back(m);
  }
  return masks;
}

}  // namespace

TEST_CASE("the articulated fit brings a displaced model back onto its voxels, bones unchanged",
          "[tracking]") {
  const Skeleton truth = walkFrame(20);
  const BodyModel model = BodyModel::fromSkeleton(truth);
  const auto voxels = test::modelVoxels(model, truth);
  const DistanceField field(voxels, test::gridOf(voxels));
  // Start: the body 4 cm aside, the left arm swung 20 degrees forward, the right knee bent 20
  // degrees.
  Skeleton start = truth;
  for (auto& p : start.position) p += Eigen::Vector3d(0.03, -0.025, 0.0);
  auto swing = [&](Joint pivot, std::initializer_list<Joint> moved, double degrees) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
    for (Joint j : moved) start.set(j, start[pivot] + R * (start[j] - start[pivot]));
  };
  swing(Joint::LShoulder, {Joint::LElbow, Joint::LWrist}, 20);
  swing(Joint::RKnee, {Joint::RAnkle}, 20);
  const double before = poseErrorMm(truth, start);
  ArticulatedFitOptions o;
  o.iterations = 10;
  Skeleton pose = start;
  const ArticulatedFit fit = fitArticulated(voxels, field, model, pose, o);
  REQUIRE(fit.applied);
  CHECK(fit.cost_after < fit.cost_before);
  CAPTURE(before, poseErrorMm(truth, pose));
  CHECK(before > 35.0);
  CHECK(poseErrorMm(truth, pose) < 10.0);
  for (int j = 0; j < kNumJoints; ++j)
    if (static_cast<Joint>(j) != Joint::Pelvis)
      CHECK(pose.boneLength(static_cast<Joint>(j)) ==
            Approx(truth.boneLength(static_cast<Joint>(j))).epsilon(1e-6));
}

TEST_CASE("a torso that reaches below the pelvis explains the buttocks' voxels: the body stays up",
          "[tracking]") {
  // The subject's buttocks and hips reach below the pelvis joint: its voxels are the model's with
  // the torso 12 cm longer there. Fitted from the true pose, a torso that ends at the pelvis is
  // pulled down towards those voxels, the whole body with it; one that reaches them is not. The
  // pull is the voxel term's, so it is measured at that term's full weight.
  const Skeleton truth = test::armsAtSides(walkFrame(0), 8);
  BodyModel subject = BodyModel::fromSkeleton(truth);
  subject.cylinder(BodyPart::Torso).distal_extension = 0.12;
  const auto voxels = test::modelVoxels(subject, truth);
  const DistanceField field(voxels, test::gridOf(voxels));
  ArticulatedFitOptions o;
  o.iterations = 8;
  o.voxel_weight = 1.0;
  // How far the fit moves the pelvis and the wrists from the truth.
  auto drift = [&](const BodyModel& model, Joint j) {
    Skeleton pose = truth;
    fitArticulated(voxels, field, model, pose, o);
    return (pose[j] - truth[j]).norm();
  };
  BodyModel paper = subject;
  paper.cylinder(BodyPart::Torso).distal_extension = 0.0;
  const double with = drift(subject, Joint::Pelvis), without = drift(paper, Joint::Pelvis);
  CAPTURE(with, without);
  CHECK(with < 0.003);
  CHECK(without > 2 * with + 0.002);
  CHECK(drift(subject, Joint::LWrist) < drift(paper, Joint::LWrist));
}

TEST_CASE("the articulated fit keeps a forearm out of the torso", "[tracking]") {
  // The fit starts with the right forearm folded into the torso, where the two-sided terms alone
  // are content (inside voxels; the forearm's own voxels beyond their reach). The penetration term
  // must push it out (where to is the other terms' and the tracker's business: here, with the
  // forearm's voxels out of reach, it comes out wherever the push sends it).
  const Skeleton truth = walkFrame(0);
  const BodyModel model = BodyModel::fromSkeleton(truth);
  Skeleton folded = truth;
  const Eigen::Vector3d into_torso =
      (truth[Joint::Pelvis] + 0.3 * (truth[Joint::Neck] - truth[Joint::Pelvis]) -
       truth[Joint::RElbow])
          .normalized();
  folded.set(Joint::RWrist, truth[Joint::RElbow] +
                                into_torso * (truth[Joint::RWrist] - truth[Joint::RElbow]).norm());
  const auto voxels = test::modelVoxels(model, truth);
  const DistanceField field(voxels, test::gridOf(voxels));
  auto axisGap =
      [&](const Skeleton& s) {  // distance of the wrist from the torso axis, in torso radii
        const Eigen::Vector3d a = s[Joint::Neck], d = s[Joint::Pelvis] - s[Joint::Neck];
        const double t = std::clamp((s[Joint::RWrist] - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
        return (s[Joint::RWrist] - (a + t * d)).norm() / model.cylinder(BodyPart::Torso).radius;
      };
  REQUIRE(axisGap(folded) < 0.6);
  Skeleton pose = folded;
  ArticulatedFitOptions o;
  o.iterations = 8;
  fitArticulated(voxels, field, model, pose, o);
  CAPTURE(axisGap(pose));
  CHECK(axisGap(pose) > 0.75);
  o.penetration_weight = 0;  // and without the term the forearm stays inside
  Skeleton unguarded = folded;
  fitArticulated(voxels, field, model, unguarded, o);
  CAPTURE(axisGap(unguarded));
  CHECK(axisGap(unguarded) < 0.6);
}

TEST_CASE(
    "the articulated fit's cost tells crossed legs from the true ones, and leaves uncrossed legs "
    "alone",
    "[tracking]") {
  // Mid-stride the knees and ankles are far apart; swapped (each thigh reaching across to the other
  // leg's knee) the legs still lie in leg voxels, and the two-sided terms hardly tell them apart.
  const Skeleton truth = walkFrame(15);
  const BodyModel model = BodyModel::fromSkeleton(truth);
  const auto voxels = test::modelVoxels(model, truth);
  const DistanceField field(voxels, test::gridOf(voxels));
  Skeleton crossed = truth;
  crossed.set(Joint::LKnee, truth[Joint::RKnee]);
  crossed.set(Joint::RKnee, truth[Joint::LKnee]);
  crossed.set(Joint::LAnkle, truth[Joint::RAnkle]);
  crossed.set(Joint::RAnkle, truth[Joint::LAnkle]);
  const Eigen::Vector3d left = (truth[Joint::LHip] - truth[Joint::RHip]).normalized();
  const double knees = (truth[Joint::LKnee] - truth[Joint::RKnee]).dot(left);
  const double ankles = (truth[Joint::LAnkle] - truth[Joint::RAnkle]).dot(left);
  ArticulatedFitOptions defaults;
  const double m =
      defaults.crossing_margin;  // crossing by less is allowed (feet set down on one line)
  REQUIRE(knees > m + 0.03);     // the true legs are side by side, the left one on the left
  REQUIRE(ankles > m + 0.03);
  auto cost = [&](Skeleton pose, double weight) {
    ArticulatedFitOptions o;
    o.iterations = 1;
    o.crossing_weight = weight;
    return fitArticulated(voxels, field, model, pose, o).cost_before;
  };
  // The true pose pays nothing for the term.
  CHECK(cost(truth, 4.0) == Approx(cost(truth, 0.0)).epsilon(1e-12));
  // The crossed one pays for how far each joint lies across, beyond the margin.
  const double penalty = cost(crossed, 4.0) - cost(crossed, 0.0);
  CAPTURE(cost(truth, 0.0), cost(crossed, 0.0), penalty);
  CHECK(penalty ==
        Approx(4.0 * ((knees - m) * (knees - m) + (ankles - m) * (ankles - m))).epsilon(1e-6));
  CHECK(cost(crossed, 4.0) > cost(truth, 4.0) + 0.5 * penalty);
}

TEST_CASE("the distance from a segment to a viewing ray matches dense sampling", "[tracking]") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng));
    // Every fifth segment is parallel to its ray (the closed form's degenerate case).
    const Ray ray{Eigen::Vector3d(u(rng), u(rng), u(rng)),
                  Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()};
    const Eigen::Vector3d b = trial % 5 == 0 ? Eigen::Vector3d(a + 0.7 * ray.direction)
                                             : Eigen::Vector3d(u(rng), u(rng), u(rng));
    double best = 1e9;
    for (int k = 0; k <= 4000; ++k) {
      const Eigen::Vector3d p = a + (k / 4000.0) * (b - a) - ray.origin;
      best = std::min(best, (p - p.dot(ray.direction) * ray.direction).norm());
    }
    CHECK(segmentRayDistance(a, b, ray) == Approx(best).margin(2e-4));
  }
}

TEST_CASE(
    "silhouette rays pass through their masks' pixels, about max_rays of them, none from a camera "
    "left out",
    "[tracking]") {
  const Rig rig = test::ringRig(4);
  const test::Scene scene{
      std::make_shared<test::VerticalCylinder>(Eigen::Vector2d(0.1, -0.1), 0.25, 0.0, 1.8)};
  std::vector<cv::Mat> masks;
  for (const Camera& cam : rig.cameras) masks.push_back(test::renderMask(cam, scene));
  masks[2] = cv::Mat();  // C3 left out
  const std::vector<Ray> rays = silhouetteRays(rig.cameras, masks, 600);
  CHECK(rays.size() > 400);
  CHECK(rays.size() < 800);
  std::array<int, 4> per_camera{};
  for (const Ray& ray : rays) {
    int owner = -1;
    for (int c = 0; c < 4; ++c)
      if ((ray.origin - rig.cameras[c].centre()).norm() < 1e-9) owner = c;
    REQUIRE(owner >= 0);
    ++per_camera[owner];
    const auto px = rig.cameras[owner].project(ray.origin + 4.0 * ray.direction);
    REQUIRE(px);
    const Eigen::Vector2i pixel = Camera::pixelOf(*px);
    CHECK(masks[owner].at<std::uint8_t>(pixel.y(), pixel.x()) > 0);
    CHECK(scene[0]->hit(ray) > 0);  // so the ray meets the cylinder itself
  }
  CHECK(per_camera[2] == 0);
  for (int c : {0, 1, 3}) CHECK(per_camera[c] > 100);
}

namespace {

// A visual hull from few cameras has phantom volume beside the body. Here: the true body's voxels
// plus a phantom blob, `thickness` forearm radii thick, where the right forearm would be bent 50
// degrees forward. The silhouettes are the true voxels' projections in a ring of 4 cameras.
struct PhantomForearm {
  Skeleton truth, bent;
  BodyModel model;
  std::vector<Eigen::Vector3f> voxels;
  std::vector<Ray> rays;
};

PhantomForearm phantomForearm(double thickness) {
  PhantomForearm s;
  s.truth = walkFrame(0);
  s.model = BodyModel::fromSkeleton(s.truth);
  const Skeleton& truth = s.truth;
  const Eigen::Vector3d up = (truth[Joint::Neck] - truth[Joint::Pelvis]).normalized();
  const Eigen::Vector3d upper = truth[Joint::RElbow] - truth[Joint::RShoulder];
  const Eigen::Vector3d axis = upper.cross(up).normalized();  // bends the forearm ahead of the body
  s.bent = truth;
  s.bent.set(Joint::RWrist,
             truth[Joint::RElbow] + Eigen::AngleAxisd(50 * M_PI / 180, axis) *
                                        (truth[Joint::RWrist] - truth[Joint::RElbow]));
  s.voxels = test::modelVoxels(s.model, truth);
  const Rig rig = test::ringRig(4);
  const std::vector<cv::Mat> masks = voxelMasks(rig, s.voxels);
  const double r = s.model.cylinder(BodyPart::RLowerArm).radius;
  std::unordered_set<std::int64_t> seen;
  for (const auto& v : s.voxels) seen.insert(test::cellKey(v));
  for (const auto& p :
       solidCylinder(s.bent[Joint::RElbow], s.bent[Joint::RWrist], thickness * r, 0.02))
    if (seen.insert(test::cellKey(p)).second) s.voxels.push_back(p);
  s.rays = silhouetteRays(rig.cameras, masks);
  return s;
}

}  // namespace

TEST_CASE("the silhouette term takes a forearm out of phantom voxels that the voxel terms prefer",
          "[tracking]") {
  // The voxel terms rate the bent forearm better (it explains the blob and lies in voxels); the
  // silhouettes are covered only by the straight one.
  const PhantomForearm s = phantomForearm(1.6);
  const DistanceField field(s.voxels, test::gridOf(s.voxels));
  REQUIRE(s.rays.size() > 500);
  auto cost = [&](Skeleton pose, const std::vector<Ray>& with) {
    ArticulatedFitOptions o;
    o.iterations = 1;
    o.voxel_weight = 1.0;
    return fitArticulated(s.voxels, field, s.model, pose, o, with).cost_before;
  };
  CAPTURE(cost(s.truth, {}), cost(s.bent, {}), cost(s.truth, s.rays), cost(s.bent, s.rays));
  REQUIRE(cost(s.bent, {}) < cost(s.truth, {}));  // the premise: voxels alone prefer the phantom
  CHECK(cost(s.truth, s.rays) < cost(s.bent, s.rays));
  auto wristError = [&](const Skeleton& p) {
    return (p[Joint::RWrist] - s.truth[Joint::RWrist]).norm();
  };
  ArticulatedFitOptions o;
  o.iterations = 25;
  Skeleton with_rays = s.bent, without = s.bent;
  fitArticulated(s.voxels, field, s.model, with_rays, o, s.rays);
  fitArticulated(s.voxels, field, s.model, without, o);
  CAPTURE(wristError(s.bent), wristError(with_rays), wristError(without));
  CHECK(wristError(with_rays) < 0.03);
  CHECK(wristError(without) > 0.10);
}

TEST_CASE("at the default voxel weight a forearm leaves a phantom blob that holds it at weight 1",
          "[tracking]") {
  // A blob 2.5-3 forearm radii thick: every voxel explained is worth so much at weight 1 that the
  // fit started in it stays there, though the silhouettes rate the straight forearm better.
  const PhantomForearm s = phantomForearm(GENERATE(2.5, 3.0));
  const DistanceField field(s.voxels, test::gridOf(s.voxels));
  auto fittedWristError = [&](double voxel_weight) {
    ArticulatedFitOptions o;
    o.iterations = 25;
    o.voxel_weight = voxel_weight;
    Skeleton pose = s.bent;
    fitArticulated(s.voxels, field, s.model, pose, o, s.rays);
    return (pose[Joint::RWrist] - s.truth[Joint::RWrist]).norm();
  };
  const double at_default = fittedWristError(ArticulatedFitOptions().voxel_weight);
  const double at_one = fittedWristError(1.0);
  CAPTURE(at_default, at_one);
  CHECK(at_one > 0.15);
  CHECK(at_default < 0.03);
}

TEST_CASE("model points outside the carved volume are not asked to lie near voxels", "[tracking]") {
  // The volume's edge cuts through the right forearm: its outer part has no voxels (none are carved
  // there), which says nothing about where it is.
  const Skeleton truth = walkFrame(10);
  const BodyModel model = BodyModel::fromSkeleton(truth);
  const Eigen::Vector3d elbow = truth[Joint::RElbow], wrist = truth[Joint::RWrist];
  const int k = std::abs(wrist.x() - elbow.x()) > std::abs(wrist.y() - elbow.y())
                    ? 0
                    : 1;  // the axis it reaches along most
  const double edge = 0.5 * (elbow[k] + wrist[k]);
  const bool beyond_max = wrist[k] > elbow[k];
  Box3d volume{Eigen::Vector3d::Constant(-10), Eigen::Vector3d::Constant(10)};
  (beyond_max ? volume.max : volume.min)[k] = edge;
  std::vector<Eigen::Vector3f> voxels;
  for (const auto& v : test::modelVoxels(model, truth))
    if (beyond_max ? v[k] <= edge : v[k] >= edge) voxels.push_back(v);
  const DistanceField field(voxels, test::gridOf(voxels));
  ArticulatedFitOptions o;
  o.iterations = 10;
  Skeleton exempt = truth, charged = truth;
  ArticulatedFitOptions with_volume = o;
  with_volume.volume = volume;
  fitArticulated(voxels, field, model, exempt, with_volume);
  fitArticulated(voxels, field, model, charged, o);
  auto wristMoved = [&](const Skeleton& s) { return (s[Joint::RWrist] - wrist).norm(); };
  CAPTURE(wristMoved(exempt), wristMoved(charged));
  CHECK(wristMoved(exempt) < 0.02);
  CHECK(wristMoved(charged) > 0.04);  // charged for the missing voxels, the forearm is pulled in
}

TEST_CASE("with the floor set, model points below the volume's floor are asked to lie near voxels",
          "[tracking]") {
  // The model sunk 12 cm: its shins' ends pass below the floor, under the lowest voxels. Exempt as
  // outside the volume they cost nothing; with `floor` set they cost their distance to the voxels.
  const Skeleton truth = walkFrame(10);
  const BodyModel model = BodyModel::fromSkeleton(truth);
  const auto voxels = test::modelVoxels(model, truth);
  const DistanceField field(voxels, test::gridOf(voxels));
  float lowest = voxels.front().z();
  for (const auto& v : voxels) lowest = std::min(lowest, v.z());
  const Box3d volume{Eigen::Vector3d(-10, -10, lowest - 0.05), Eigen::Vector3d::Constant(10)};
  auto costAt = [&](const Skeleton& start, bool floor) {
    ArticulatedFitOptions o;
    o.iterations = 1;
    o.volume = volume;
    o.floor = floor;
    Skeleton pose = start;
    return fitArticulated(voxels, field, model, pose, o).cost_before;
  };
  Skeleton sunk = truth;
  for (auto& p : sunk.position) p.z() -= 0.12;
  CAPTURE(costAt(sunk, false), costAt(sunk, true));
  CHECK(costAt(sunk, true) > costAt(sunk, false) + 1e-5);
  // Nothing of the model below the floor: the same cost either way.
  CHECK(costAt(truth, true) == Approx(costAt(truth, false)).epsilon(1e-9));
}

TEST_CASE("the distance field's gradient is its interpolant's", "[tracking]") {
  const Skeleton truth = walkFrame(5);
  const auto voxels = test::modelVoxels(BodyModel::fromSkeleton(truth), truth);
  const DistanceField field(voxels, test::gridOf(voxels));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(-0.15, 0.15);
  int compared = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d x = voxels[rng() % voxels.size()].cast<double>() +
                              Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    Eigen::Vector3d gradient;
    const double d = field.distance(x, &gradient);
    CHECK(d == field.distance(x));
    Eigen::Vector3d central;
    const double h = 1e-5;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(k);
      central[k] = (field.distance(x + e) - field.distance(x - e)) / (2 * h);
    }
    // Away from the cells' faces, where the interpolant is smooth (its kinks are at the faces).
    const Eigen::Vector3d c = (x / 0.02).array() - (x / 0.02).array().floor();
    if (((c.array() - 0.5).abs() > 0.49).any()) continue;
    ++compared;
    CAPTURE(x.transpose(), gradient.transpose(), central.transpose());
    CHECK((gradient - central).norm() < 1e-4);
  }
  CHECK(compared > 100);
}

TEST_CASE("the segment-to-ray distance's gradient moves its closest point away from the ray",
          "[tracking]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    Ray ray;
    ray.origin = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 3;
    ray.direction = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    Eigen::Vector3d closest, away;
    const double d = segmentRayDistance(a, b, ray, &closest, &away);
    // The closest point lies on the segment at that distance from the line.
    const Eigen::Vector3d rel = closest - ray.origin;
    CHECK((rel - rel.dot(ray.direction) * ray.direction).norm() == Approx(d).margin(1e-9));
    CHECK(((closest - a).cross(b - a)).norm() < 1e-9);
    // Moving the whole segment by a small step s changes the distance by about away . s.
    const Eigen::Vector3d s = 1e-6 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    CHECK((segmentRayDistance(a + s, b + s, ray) - d) == Approx(away.dot(s)).margin(1e-11));
  }
}

TEST_CASE("one step with the analytic Jacobian moves the model as the forward-difference one does",
          "[tracking]") {
  // Every term active: voxels, model samples, silhouette rays, an arm in the torso (penetration),
  // crossed knees and the twist; a limb held.
  const Skeleton truth = walkFrame(20);
  const BodyModel model = BodyModel::fromSkeleton(truth);
  const auto voxels = test::modelVoxels(model, truth);
  const DistanceField field(voxels, test::gridOf(voxels));
  const Rig rig = test::ringRig(4);
  const std::vector<Ray> rays = silhouetteRays(rig.cameras, voxelMasks(rig, voxels));
  Skeleton start = truth;
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (auto& p : start.position)
    p = truth[Joint::Pelvis] + turn * (p - truth[Joint::Pelvis]) +
        Eigen::Vector3d(0.03, -0.02, 0.01);
  auto swing = [&](Joint pivot, std::initializer_list<Joint> moved, double degrees,
                   const Eigen::Vector3d& axis) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(degrees * M_PI / 180, axis.normalized()).toRotationMatrix();
    for (Joint j : moved) start.set(j, start[pivot] + R * (start[j] - start[pivot]));
  };
  swing(Joint::LShoulder, {Joint::LElbow, Joint::LWrist}, 25, Eigen::Vector3d::UnitY());
  swing(Joint::RElbow, {Joint::RWrist}, 100, Eigen::Vector3d::UnitZ());  // towards the torso
  swing(Joint::RHip, {Joint::RKnee, Joint::RAnkle}, 20, Eigen::Vector3d::UnitX());
  swing(Joint::Neck, {Joint::Head}, 15, Eigen::Vector3d::UnitX());
  // Once with the shoulders fixed, once sliding (their columns too).
  const double slide = GENERATE(0.0, 0.01);
  CAPTURE(slide);
  ArticulatedFitOptions analytic;
  analytic.iterations = 1;
  analytic.held_chains = 1u << 3;  // the right leg
  analytic.shoulder_slide_weight = slide;
  ArticulatedFitOptions numeric = analytic;
  numeric.analytic_jacobian = false;
  Skeleton a = start, n = start;
  const ArticulatedFit fa = fitArticulated(voxels, field, model, a, analytic, rays);
  const ArticulatedFit fn = fitArticulated(voxels, field, model, n, numeric, rays);
  REQUIRE(fa.applied);
  REQUIRE(fn.applied);
  CHECK(fa.cost_before == Approx(fn.cost_before).epsilon(1e-12));
  double moved = 0, apart = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    moved = std::max(moved, (n.position[j] - start.position[j]).norm());
    apart = std::max(apart, (a.position[j] - n.position[j]).norm());
  }
  CAPTURE(moved, apart, fa.cost_after, fn.cost_after);
  CHECK(moved > 0.02);          // a real step, not a standstill
  CHECK(apart < 0.05 * moved);  // the same step, to a few per cent (the min over parts has kinks)
  CHECK(fa.cost_after == Approx(fn.cost_after).epsilon(0.05));
  // The held leg turns only with the body: its angles to the torso axis and at the knee stay.
  auto angle = [](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    return std::acos(u.normalized().dot(v.normalized()));
  };
  for (const Skeleton* s : {&a, &n}) {
    const Skeleton& p = *s;
    CHECK(angle(p[Joint::RKnee] - p[Joint::RHip], p[Joint::Neck] - p[Joint::Pelvis]) ==
          Approx(angle(start[Joint::RKnee] - start[Joint::RHip],
                       start[Joint::Neck] - start[Joint::Pelvis]))
              .margin(1e-6));
    CHECK(angle(p[Joint::RAnkle] - p[Joint::RKnee], p[Joint::RKnee] - p[Joint::RHip]) ==
          Approx(angle(start[Joint::RAnkle] - start[Joint::RKnee],
                       start[Joint::RKnee] - start[Joint::RHip]))
              .margin(1e-6));
  }
}

TEST_CASE(
    "only the hinge term tells a body with bent knees from the same body facing the other way",
    "[tracking]") {
  // The walk's frame with the most bent knee, and the same body facing the other way.
  double knee_degrees = 0;
  const Skeleton pose = test::mostBentKnee(builtinMotion("walk", 60, 60).frames, &knee_degrees);
  const Skeleton turned_pose = mirrored(pose);
  CAPTURE(knee_degrees);
  REQUIRE(knee_degrees > 25);
  const BodyModel model = BodyModel::fromSkeleton(pose);
  const auto voxels = test::modelVoxels(model, pose);
  const DistanceField field(voxels, test::gridOf(voxels));
  ArticulatedFitOptions o;
  // Every other term sees the same geometry.
  const double own = articulatedCost(voxels, field, model, pose, o);
  const double turned = articulatedCost(voxels, field, model, turned_pose, o);
  CAPTURE(own, turned);
  CHECK(turned == Approx(own).epsilon(0.02));
  // Knees bend one way: turned round, the bent knee points forwards, and that costs.
  o.hinge_weight = 1e-3;
  const double own_hinged = articulatedCost(voxels, field, model, pose, o);
  const double turned_hinged = articulatedCost(voxels, field, model, turned_pose, o);
  CAPTURE(own_hinged, turned_hinged);
  CHECK(own_hinged == Approx(own).epsilon(1e-9));  // the true pose bends every hinge its own way
  CHECK(turned_hinged > own_hinged + 1e-4);
  // ... and that is all of the difference: hingeCost, by which the tracker turns a body round, is
  // the cost's own hinge term (on a model mirrored with the pose, every other term is the same).
  CHECK(hingeCost(pose, o) == 0.0);
  const double rest_turned =
      articulatedCost(voxels, field, model.mirrored(), turned_pose, o) - hingeCost(turned_pose, o);
  CHECK(hingeCost(turned_pose, o) > 1e-4);
  CHECK(rest_turned == Approx(own_hinged).epsilon(1e-6));
}

TEST_CASE("the knee-plane term costs a knee bent across the hips' forward plane, not along it",
          "[tracking]") {
  // The walk's frame with the most bent knee: its knees bend in the hips' forward plane. The same
  // pose with only the hips' line turned 30 degrees about the torso's axis: each knee then bends
  // partly sideways.
  double knee_degrees = 0;
  const Skeleton pose = test::mostBentKnee(builtinMotion("walk", 60, 60).frames, &knee_degrees);
  REQUIRE(knee_degrees > 25);
  const Eigen::Vector3d axis = (pose[Joint::Neck] - pose[Joint::Pelvis]).normalized();
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(30.0 * M_PI / 180.0, axis).toRotationMatrix();
  Skeleton hips_turned = pose;
  for (Joint j : {Joint::LHip, Joint::RHip})
    hips_turned.set(j, pose[Joint::Pelvis] + turn * (pose[j] - pose[Joint::Pelvis]));
  const BodyModel model = BodyModel::fromSkeleton(pose);
  const auto voxels = test::modelVoxels(model, pose);
  const DistanceField field(voxels, test::gridOf(voxels));
  ArticulatedFitOptions o;
  auto termOf = [&](const Skeleton& s) {
    ArticulatedFitOptions with = o;
    with.knee_plane_weight = 1.0;
    return articulatedCost(voxels, field, model, s, with) -
           articulatedCost(voxels, field, model, s, o);
  };
  CAPTURE(termOf(pose), termOf(hips_turned));
  CHECK(termOf(pose) < 2 * 0.03 * 0.03);  // a share under 0.03 on each knee
  // sin(30 degrees) of the bent shin's share square to its thigh, on at least one knee.
  CHECK(termOf(hips_turned) > 0.25 * std::pow(std::sin(knee_degrees * M_PI / 180.0) * 0.5, 2));
}

TEST_CASE("a shoulder raised with its arm is followed by the fit only where the shoulders slide",
          "[tracking]") {
  // The truth: the left arm held out sideways, its shoulder raised 5 cm above where the
  // template's shoulders rest (as a clavicle lifts with the arm). The start: the same pose with
  // that shoulder and arm at rest. Voxels from the model at the truth, and its silhouettes in a
  // ring of four cameras.
  Skeleton truth = walkFrame(20);
  const Eigen::Vector3d up = (truth[Joint::Neck] - truth[Joint::Pelvis]).normalized();
  const Eigen::Vector3d out = torsoLeft(truth);
  truth.set(Joint::LElbow, truth[Joint::LShoulder] + truth.boneLength(Joint::LElbow) * out);
  truth.set(Joint::LWrist, truth[Joint::LElbow] + truth.boneLength(Joint::LWrist) * out);
  Skeleton start = truth;
  constexpr double kRaise = 0.05;
  for (Joint j : {Joint::LShoulder, Joint::LElbow, Joint::LWrist})
    truth.set(j, truth[j] + kRaise * up);
  const BodyModel model = BodyModel::fromSkeleton(truth);
  const auto voxels = test::modelVoxels(model, truth);
  const DistanceField field(voxels, test::gridOf(voxels));
  const Rig rig = test::ringRig(4);
  const std::vector<Ray> rays = silhouetteRays(rig.cameras, voxelMasks(rig, voxels));
  auto shoulderOff = [&](double slide) {
    ArticulatedFitOptions o;
    o.iterations = 10;
    o.shoulder_slide_weight = slide;
    Skeleton pose = start;
    REQUIRE(fitArticulated(voxels, field, model, pose, o, rays).applied);
    for (Joint j : {Joint::LElbow, Joint::LWrist, Joint::RElbow, Joint::Neck})
      CHECK(pose.boneLength(j) == Approx(truth.boneLength(j)).epsilon(1e-6));
    // The shoulder's height over the neck along the torso, against the truth's.
    auto height = [](const Skeleton& s) {
      const Eigen::Vector3d axis = (s[Joint::Neck] - s[Joint::Pelvis]).normalized();
      return (s[Joint::LShoulder] - s[Joint::Neck]).dot(axis);
    };
    return std::abs(height(pose) - height(truth));
  };
  const double fixed = shoulderOff(0.0), sliding = shoulderOff(0.01);
  CAPTURE(fixed, sliding);
  CHECK(fixed == Approx(kRaise).margin(1e-6));  // rigid on the torso
  // Up a third of the way or more: the spring (0.01 per m^2, the tracker's default) holds back
  // the rest, as it holds a shoulder the voxels do not lift.
  CHECK(sliding < 0.67 * kRaise);
}

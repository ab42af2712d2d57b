#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <tuple>

#include <unordered_set>

#include "poses.h"
#include "scene.h"
#include "voxcap/core/voxel_index.h"
#include "voxcap/fitting/distance_field.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/tracking/detection_seeds.h"
#include "voxcap/tracking/global_fit.h"
#include "voxcap/tracking/head_tracker.h"
#include "voxcap/tracking/joint_limits.h"
#include "voxcap/tracking/limb_icp.h"
#include "voxcap/tracking/torso_tracker.h"
#include "voxcap/tracking/tracker.h"
#include "voxcap/tracking/voxel_labelling.h"
#include "voxcap/tracking/voxel_lattice.h"
#include "voxcap/tracking/segment_count.h"

using namespace voxcap;

namespace {

using test::solidCylinder;

// The outer layer (one grid step thick) of a solid capped cylinder: what surface voxels look like.
std::vector<Eigen::Vector3f> shellCylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                           double r, double size) {
  std::vector<Eigen::Vector3f> out;
  const Eigen::Vector3d d = b - a;
  for (const auto& p : solidCylinder(a, b, r, size)) {
    const Eigen::Vector3d x = p.cast<double>();
    const double t = (x - a).dot(d) / d.squaredNorm();
    const double radial = (x - (a + t * d)).norm();
    if (radial > r - size || t * d.norm() < size || (1 - t) * d.norm() < size) out.push_back(p);
  }
  return out;
}

std::vector<Eigen::Vector3f> solidSphere(const Eigen::Vector3d& c, double r, double size) {
  std::vector<Eigen::Vector3f> out;
  for (double z = c.z() - r; z <= c.z() + r; z += size)
    for (double y = c.y() - r; y <= c.y() + r; y += size)
      for (double x = c.x() - r; x <= c.x() + r; x += size)
        if ((Eigen::Vector3d(x, y, z) - c).norm() <= r) out.emplace_back(x, y, z);
  return out;
}

LabelledCloud::Ptr labelled(const std::vector<Eigen::Vector3f>& pts, int label) {
  LabelledCloud::Ptr c(new LabelledCloud);
  for (const auto& p : pts)
    c->push_back(VoxelPoint(p.x(), p.y(), p.z(), static_cast<std::uint32_t>(label)));
  return c;
}

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

}  // namespace

TEST_CASE("the pivot warp rotates about its pivot and keeps the pivot fixed", "[tracking]") {
  WarpPointPivot warp(Eigen::Vector3f(1, 2, 3));
  Eigen::VectorXf p(3);
  p << 0, 0, static_cast<float>(M_PI / 2);
  warp.setParam(p);
  VoxelPoint in(1, 2, 3), out;
  warp.warpPoint(in, out);
  CHECK(out.getVector3fMap().isApprox(Eigen::Vector3f(1, 2, 3), 1e-6f));
  in = VoxelPoint(2, 2, 3);
  warp.warpPoint(in, out);
  CHECK((out.getVector3fMap() - Eigen::Vector3f(1, 3, 3)).norm() < 1e-5f);
}

TEST_CASE("the label-distance rejector drops pairs of other parts or too far apart", "[tracking]") {
  LabelledCloud::Ptr src = labelled({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, 3);
  LabelledCloud::Ptr tgt = labelled({{0, 0, 0.01f}, {1, 0, 0.01f}, {2, 0, 0.5f}}, 3);
  (*tgt)[1].label = 5;
  LabelDistanceRejector rej;
  rej.setClouds(src, tgt);
  rej.setMaxDistance(0.1f);
  pcl::Correspondences in{{0, 0, 0.0001f}, {1, 1, 0.0001f}, {2, 2, 0.25f}}, out;
  rej.getRemainingCorrespondences(in, out);
  REQUIRE(out.size() == 1);
  CHECK(out[0].index_query == 0);
}

TEST_CASE("the pivot estimation finds a rotation about its pivot exactly, in closed form",
          "[tracking]") {
  const Eigen::Vector3f pivot(0.3f, -0.2f, 1.1f);
  const Eigen::Matrix3f R =
      Eigen::AngleAxisf(0.6f, Eigen::Vector3f(0.2f, -1.0f, 0.5f).normalized()).toRotationMatrix();
  pcl::PointCloud<VoxelPoint> src, tgt;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  pcl::Correspondences pairs;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3f p = pivot + Eigen::Vector3f(u(rng), u(rng), u(rng));
    const Eigen::Vector3f q = pivot + R * (p - pivot);
    src.push_back(VoxelPoint(p.x(), p.y(), p.z()));
    tgt.push_back(VoxelPoint(q.x(), q.y(), q.z()));
    pairs.emplace_back(i, 39 - i,
                       0.0f);  // the target stored in reverse: pairs, not positions, decide
  }
  std::reverse(tgt.begin(), tgt.end());
  PivotRotationEstimation estimation(pivot);
  Eigen::Matrix4f T;
  estimation.estimateRigidTransformation(src, tgt, pairs, T);
  CHECK(T.topLeftCorner<3, 3>().isApprox(R, 1e-4f));
  CHECK((T.topLeftCorner<3, 3>() * pivot + T.block<3, 1>(0, 3) - pivot).norm() <
        1e-5f);  // the pivot stays
}

TEST_CASE("pivot voxels count those inside a segment's cylinder, as a direct test of each does",
          "[tracking]") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<Eigen::Vector3f> voxels;
  for (int i = 0; i < 3000; ++i) voxels.emplace_back(u(rng), u(rng), 1.0f + u(rng));
  const Eigen::Vector3f pivot(0.05f, -0.02f, 1.1f);
  for (const float reach : {0.0f, 0.35f}) {
    const PivotVoxels near(voxels, pivot, reach);
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Vector3f dir = Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized();
      const float lo = 0.05f * (trial % 3), hi = 0.3f, radius = 0.06f + 0.002f * trial;
      int want = 0;
      for (const auto& v : voxels) {
        const Eigen::Vector3f q = v - pivot;
        if (reach > 0 && q.norm() > reach) continue;
        const float t = q.dot(dir);
        want += t >= lo && t <= hi && (q - t * dir).norm() <= radius;
      }
      CAPTURE(reach, trial);
      // The same test up to float rounding at the cylinder's surface: within a voxel or two.
      CHECK(std::abs(near.countInside(dir, lo, hi, radius) - want) <= 2);
      CHECK(want > 0);
    }
  }
}

TEST_CASE("the voxel lattice finds the nearest voxel of the given labels, as brute force does",
          "[tracking]") {
  // Voxels of three parts on a 2 cm grid (an offset origin, as carved), queried anywhere around
  // them.
  LabelledCloud::Ptr voxels(new LabelledCloud);
  for (const auto& p : solidCylinder({0.013, -0.207, 1.0}, {0.013, -0.207, 1.5}, 0.15, 0.02))
    voxels->push_back(VoxelPoint(p.x(), p.y(), p.z(), 2));
  for (const auto& p : solidCylinder({0.21, -0.207, 1.41}, {0.41, -0.207, 1.21}, 0.05, 0.02))
    if (p.x() > 0.17f) voxels->push_back(VoxelPoint(p.x(), p.y(), p.z(), 3));
  for (const auto& p : solidCylinder({-0.21, -0.207, 1.41}, {-0.41, -0.207, 1.61}, 0.05, 0.02))
    if (p.x() < -0.17f) voxels->push_back(VoxelPoint(p.x(), p.y(), p.z(), 5));
  const VoxelLattice lattice(voxels, test::gridOf(*voxels), 0.3);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> x(-0.6f, 0.6f), y(-0.5f, 0.1f), z(0.8f, 1.8f);
  int found = 0, none = 0;
  for (int q = 0; q < 3000; ++q) {
    const Eigen::Vector3f p(x(rng), y(rng), z(rng));
    const unsigned labels = q % 3 == 0 ? 1u << 3 : (q % 3 == 1 ? (1u << 3 | 1u << 2) : ~0u);
    const float reach = q % 2 ? 0.08f : 0.3f;
    float best = reach * reach;
    int want = -1;
    for (std::size_t n = 0; n < voxels->size(); ++n) {
      if (!(labels >> (*voxels)[n].label & 1u)) continue;
      const float d2 = ((*voxels)[n].getVector3fMap() - p).squaredNorm();
      if (d2 < best || (d2 == best && want >= 0 && static_cast<int>(n) < want))
        best = d2, want = static_cast<int>(n);
    }
    float squared = -1;
    const int got = lattice.nearest(p, labels, reach, squared);
    CAPTURE(p.transpose(), labels, reach);
    REQUIRE(got == want);
    if (got >= 0) CHECK(squared == best);
    (got >= 0 ? found : none)++;
  }
  CHECK(found > 500);  // both outcomes exercised
  CHECK(none > 500);
}

TEST_CASE("the voxel lattice refuses two voxels in one cell", "[tracking]") {
  LabelledCloud::Ptr twice(new LabelledCloud);
  twice->push_back(VoxelPoint(0, 0, 0, 1));
  twice->push_back(VoxelPoint(0.04f, 0, 0, 1));
  twice->push_back(VoxelPoint(0.04f, 0, 0, 2));
  CHECK_THROWS_WITH(VoxelLattice(twice, test::centredGrid()),
                    Catch::Contains("points 1 and 2 share one"));
  // A query past the reach it was built for is refused, not cut short.
  LabelledCloud::Ptr one(new LabelledCloud);
  one->push_back(VoxelPoint(0, 0, 0, 1));
  const VoxelLattice lattice(one, test::gridOf(*one), 0.08);
  float squared = 0;
  CHECK_THROWS_WITH(lattice.nearest(Eigen::Vector3f::Zero(), ~0u, 0.1f, squared),
                    Catch::Contains("past the"));
}

TEST_CASE("a limb rotated 20 degrees is recovered within 3 degrees by the constrained ICP",
          "[tracking]") {
  const LimbEstimator estimator = GENERATE(LimbEstimator::PivotSvd, LimbEstimator::LM);
  CAPTURE(estimator == LimbEstimator::LM ? "lm" : "svd");
  const Eigen::Vector3d shoulder(0.2, 0.0, 1.4), elbow(0.2, 0.0, 1.12);
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 0.4, 0).normalized();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(20.0 * M_PI / 180, axis).toRotationMatrix();
  const Eigen::Vector3d moved = shoulder + R * (elbow - shoulder);
  // Voxels of the true (moved) upper arm; model points of the old pose.
  LabelledCloud::Ptr target =
      labelled(solidCylinder(shoulder, moved, 0.05, 0.02), idx(BodyPart::LUpperArm));
  Skeleton pose;
  for (int j = 0; j < kNumJoints; ++j) pose.set(static_cast<Joint>(j), Eigen::Vector3d(0, 0, 1));
  pose.set(Joint::LShoulder, shoulder);
  pose.set(Joint::LElbow, elbow);
  BodyModel model = BodyModel::fromSkeleton(pose);
  const VoxelLattice voxels(target, test::gridOf(*target), 0.12);
  const LimbFit fit =
      fitLimbSegment(partPoints(model, pose, BodyPart::LUpperArm, 0.02), LimbTarget{voxels, ~0u},
                     shoulder.cast<float>(), LimbFitOptions{30, 0.12f, estimator});
  REQUIRE(fit.ok);
  const Eigen::Vector3d got = fit.transform.topLeftCorner<3, 3>().cast<double>() * elbow +
                              fit.transform.block<3, 1>(0, 3).cast<double>();
  INFO("recovered elbow " << got.transpose() << ", truth " << moved.transpose());
  CHECK(angleBetween(got - shoulder, moved - shoulder) < 3.0);
  CHECK((got - shoulder).norm() ==
        Approx((elbow - shoulder).norm()).epsilon(1e-4));  // stays attached
}

TEST_CASE("joint limits straighten a hyper-extended knee and leave a lunge and bent limbs alone",
          "[tracking]") {
  // Facing +X, left +Y.
  Skeleton s;
  s.set(Joint::Pelvis, {0, 0, 0.9});
  s.set(Joint::Neck, {0, 0, 1.45});
  s.set(Joint::Head, {0, 0, 1.62});
  for (const double side : {1.0, -1.0}) {
    const bool l = side > 0;
    s.set(l ? Joint::LShoulder : Joint::RShoulder, {0, side * 0.18, 1.4});
    s.set(l ? Joint::LElbow : Joint::RElbow, {0, side * 0.2, 1.1});
    s.set(l ? Joint::LWrist : Joint::RWrist,
          {0.1, side * 0.2, 0.86});  // forearm forward: a normal bend
    s.set(l ? Joint::LHip : Joint::RHip, {0, side * 0.1, 0.9});
  }
  // Left leg: a deep lunge, the thigh forward and a little above the horizontal, the shin straight
  // down.
  s.set(Joint::LKnee, {0.42, 0.1, 0.93});
  s.set(Joint::LAnkle, {0.42, 0.1, 0.51});
  // Right leg: standing, the shin swung 20 degrees ahead of the thigh's line.
  s.set(Joint::RKnee, {0, -0.1, 0.47});
  s.set(Joint::RAnkle,
        {0.43 * std::sin(20 * M_PI / 180), -0.1, 0.47 - 0.43 * std::cos(20 * M_PI / 180)});
  const Skeleton before = s;
  applyJointLimits(s, Eigen::Vector3d::UnitY());
  CHECK((s[Joint::LAnkle] - before[Joint::LAnkle]).norm() < 1e-9);  // the lunge stays
  CHECK((s[Joint::LWrist] - before[Joint::LWrist]).norm() < 1e-9);  // so do the bent elbows
  CHECK((s[Joint::RWrist] - before[Joint::RWrist]).norm() < 1e-9);
  // The hyper-extended knee: straightened to the thigh's line, the shin's length kept.
  CHECK(s[Joint::RAnkle].x() == Approx(0.0).margin(1e-6));
  CHECK((s[Joint::RAnkle] - s[Joint::RKnee]).norm() == Approx(0.43));
  // A knee bent the right way (the foot behind) is left alone.
  s.set(Joint::RAnkle, {-0.2, -0.1, 0.1});
  const Eigen::Vector3d bent = s[Joint::RAnkle];
  applyJointLimits(s, Eigen::Vector3d::UnitY());
  CHECK((s[Joint::RAnkle] - bent).norm() < 1e-9);
}

TEST_CASE("the head is found within 1 cm after a 10 cm move", "[tracking]") {
  const Eigen::Vector3d head(0.05, 0.02, 1.62),
      moved = head + Eigen::Vector3d(0.06, -0.05, -0.06);  // 9.8 cm
  REQUIRE((moved - head).norm() > 0.095);
  std::vector<Eigen::Vector3f> v = solidSphere(moved, 0.10, 0.02);
  const auto neck = solidCylinder(moved - Eigen::Vector3d(0, 0, 0.1),
                                  moved - Eigen::Vector3d(0, 0, 0.2), 0.05, 0.02);
  const auto torso = solidCylinder(moved - Eigen::Vector3d(0, 0, 0.2),
                                   moved - Eigen::Vector3d(0, 0, 0.7), 0.16, 0.02);
  v.insert(v.end(), neck.begin(), neck.end());
  v.insert(v.end(), torso.begin(), torso.end());
  const HeadFit fit = fitHead(v, 0.02, head, head - Eigen::Vector3d(0, 0, 0.17), 0.10, 0.17);
  REQUIRE(fit.ok);
  INFO("found " << fit.head.transpose() << ", truth " << moved.transpose());
  CHECK((fit.head - moved).norm() < 0.01);
  CHECK(fit.neck.z() < fit.head.z() - 0.15);
}

TEST_CASE("the torso direction is found within 5 degrees", "[tracking]") {
  const Eigen::Vector3d neck(0, 0, 1.45);
  const Eigen::Vector3d tilted =
      Eigen::AngleAxisd(12.0 * M_PI / 180, Eigen::Vector3d::UnitX()) * Eigen::Vector3d(0, 0, -0.5);
  const auto v = solidCylinder(neck, neck + tilted, 0.15, 0.02);
  const TorsoFit fit = fitTorso(v, neck, neck, neck + Eigen::Vector3d(0, 0, -0.5),
                                Eigen::Vector3d::UnitY(), 0.5, 0.15);
  REQUIRE(fit.ok);
  CHECK(angleBetween(fit.direction, tilted) < 5.0);
  CHECK((fit.root - (neck + tilted)).norm() < 0.05);
}

TEST_CASE("Eq. (5) labels voxels of each cylinder with its own part", "[tracking]") {
  const BodyDimensions b = BodyDimensions::fromHeight(1.75);
  KinematicPose kp;
  kp.pelvis.z() = b.pelvis_height;
  for (int i = 0; i < 2; ++i) kp.shoulder_abd[i] = 0.6, kp.hip_abd[i] = 0.12;
  const Skeleton pose = forwardKinematics(b, kp);
  const BodyModel model = BodyModel::fromSkeleton(pose);
  int right = 0, total = 0;
  for (const Cylinder& c : model.cylinders()) {
    Eigen::Vector3d a, e;
    model.axis(c.part, pose, a, e);
    // Voxels of the middle half of each part's axis, inside its radius.
    const auto v = solidCylinder(a + 0.25 * (e - a), a + 0.75 * (e - a), 0.6 * c.radius, 0.02);
    const auto labels = labelVoxels(v, model, pose, LabelMethod::Mahalanobis, 0.02);
    for (auto l : labels) right += l == idx(c.part), ++total;
  }
  CHECK(total > 300);
  CHECK(static_cast<double>(right) / total > 0.9);
}

TEST_CASE("the global SVD fit removes a small rigid offset (Eq. 6)", "[tracking]") {
  // Surface voxels of a torso with an arm out sideways (no direction to slide along), and model
  // points on the same surfaces, finer and offset.
  auto target = shellCylinder({0, 0, 0.9}, {0, 0, 1.4}, 0.15, 0.02);
  const auto arm = shellCylinder({0.15, 0, 1.3}, {0.6, 0, 1.3}, 0.05, 0.02);
  target.insert(target.end(), arm.begin(), arm.end());
  std::vector<Eigen::Vector3f> model;
  const Eigen::Vector3f offset(0.035f, -0.025f, 0.02f);  // about two voxels
  auto fine = shellCylinder({0, 0, 0.9}, {0, 0, 1.4}, 0.15, 0.01);
  const auto fine_arm = shellCylinder({0.15, 0, 1.3}, {0.6, 0, 1.3}, 0.05, 0.01);
  fine.insert(fine.end(), fine_arm.begin(), fine_arm.end());
  for (const auto& p : fine) model.push_back(p + offset);
  const GlobalFit g = globalFit(model, target, 0.08, 10);
  REQUIRE(g.applied);
  CHECK(g.residual_after < g.residual_before);
  CAPTURE(g.transform(0, 3), g.transform(1, 3), g.transform(2, 3));
  // Against voxels 2 cm apart the fit cannot be exact; it must take away most of the offset.
  CHECK((g.transform.block<3, 1>(0, 3) + offset).norm() < 0.4f * offset.norm());
}

namespace {

// A subject that is exactly the cylinder model at `pose`, as a cloud (unclassified voxels count as
// surface); parts in `leave_out` left out.
LabelledCloud modelCloud(const BodyModel& model, const Skeleton& pose,
                         std::initializer_list<BodyPart> leave_out = {}) {
  LabelledCloud cloud;
  std::unordered_set<std::int64_t> seen;
  for (const Cylinder& c : model.cylinders()) {
    if (std::find(leave_out.begin(), leave_out.end(), c.part) != leave_out.end()) continue;
    Eigen::Vector3d a, e;
    model.axis(c.part, pose, a, e);
    for (const auto& p : solidCylinder(a, e, c.radius, 0.02))
      if (seen.insert(test::cellKey(p)).second) cloud.push_back(VoxelPoint(p.x(), p.y(), p.z(), 0));
  }
  return cloud;
}

// A walking pose, its model, and a tracker that has tracked the model's own voxels for 12 frames:
// enough history for the input-fault checks.
struct SteadyTracker {
  Skeleton pose = builtinMotion("walk", 60, 60).frames[10];
  BodyModel model = BodyModel::fromSkeleton(pose);
  LabelledCloud whole = modelCloud(model, pose);
  HierarchicalTracker tracker;
  explicit SteadyTracker(const TrackerOptions& options = {}) : tracker(options) {
    tracker.reset(pose, model);
    for (int f = 0; f < 12; ++f) REQUIRE(tracker.track(whole, test::gridOf(whole)).ok);
  }
};

}  // namespace

TEST_CASE(
    "a frame with a fraction of the usual voxels is skipped as an input fault, the state kept",
    "[tracking]") {
  SteadyTracker steady;
  const Skeleton& pose = steady.pose;
  const BodyModel& model = steady.model;
  const LabelledCloud& whole = steady.whole;
  HierarchicalTracker& tracker = steady.tracker;
  const Skeleton before = tracker.pose();
  // Only head and torso: the limbs' voxels, over 40% of the subject, lost.
  const LabelledCloud half = modelCloud(
      model, pose,
      {BodyPart::LUpperLeg, BodyPart::RUpperLeg, BodyPart::LLowerLeg, BodyPart::RLowerLeg,
       BodyPart::LUpperArm, BodyPart::RUpperArm, BodyPart::LLowerArm, BodyPart::RLowerArm});
  REQUIRE(half.size() < 0.6 * whole.size());
  const TrackResult faulty = tracker.track(half, test::gridOf(half));
  CHECK_FALSE(faulty.ok);
  CHECK_THAT(faulty.note, Catch::Contains("input fault"));
  for (int j = 0; j < kNumJoints; ++j)
    CHECK((tracker.pose().position[j] - before.position[j]).norm() < 1e-12);
  CHECK(tracker.track(whole, test::gridOf(whole)).ok);
  // A change that lasts (here: 15 frames) is taken as the subject's own.
  TrackerOptions o;
  o.fault_frames = 3;
  SteadyTracker patient_run(o);
  HierarchicalTracker& patient = patient_run.tracker;
  for (int f = 0; f < 3; ++f) CHECK_FALSE(patient.track(half, test::gridOf(half)).ok);
  CHECK(patient.track(half, test::gridOf(half)).ok);
  // ... and so are the frames after it: the recent counts start again from the new level, rather
  // than one frame in four getting through against the old median.
  for (int f = 0; f < 6; ++f) {
    CAPTURE(f);
    CHECK(patient.track(half, test::gridOf(half)).ok);
  }
}

TEST_CASE(
    "a frame whose voxels leave much of the fitted body uncovered is an input fault, whatever its "
    "count",
    "[tracking]") {
  // Half the subject lost from the silhouettes while false blobs make up the voxel count: the count
  // check passes, the cover of the fitted body does not.
  SteadyTracker steady;
  const Skeleton& pose = steady.pose;
  const BodyModel& model = steady.model;
  const LabelledCloud& whole = steady.whole;
  HierarchicalTracker& tracker = steady.tracker;
  const Skeleton before = tracker.pose();
  const LabelledCloud legless = modelCloud(
      model, pose,
      {BodyPart::LUpperLeg, BodyPart::RUpperLeg, BodyPart::LLowerLeg, BodyPart::RLowerLeg});
  LabelledCloud faulty = legless;
  const Eigen::Vector3d blob =
      pose[Joint::Pelvis] + Eigen::Vector3d(1.2, 0.0, 0.0);  // a false blob 1.2 m aside
  for (const auto& p : test::solidCylinder(blob, blob + Eigen::Vector3d(0, 0, 0.5), 0.12, 0.02))
    faulty.push_back(VoxelPoint(p.x(), p.y(), p.z(), 0));
  CAPTURE(faulty.size(), whole.size());
  REQUIRE(faulty.size() > 0.7 * whole.size());  // the count alone would let it through
  const TrackResult r = tracker.track(faulty, test::gridOf(faulty));
  CHECK_FALSE(r.ok);
  CHECK_THAT(r.note, Catch::Contains("cover"));
  for (int j = 0; j < kNumJoints; ++j)
    CHECK((tracker.pose().position[j] - before.position[j]).norm() < 1e-12);
  // The next good frame is tracked and says how old its prediction was.
  const TrackResult next = tracker.track(whole, test::gridOf(whole));
  CHECK(next.ok);
  CHECK(next.after_faults == 1);
  // The body's cover itself: complete on its own voxels, short by the legs without them.
  auto field = [](const LabelledCloud& cloud) {
    return DistanceField(fitVoxels(cloud).all, test::gridOf(cloud));
  };
  CHECK(bodyCover(field(whole), model, pose, 0.08) > 0.99);
  CHECK(bodyCover(field(legless), model, pose, 0.08) < 0.8);
}

TEST_CASE("a limb with no voxels near its predicted place is reported missing", "[tracking]") {
  const Skeleton pose = builtinMotion("walk", 60, 60).frames[10];
  const BodyModel model = BodyModel::fromSkeleton(pose);
  std::vector<Eigen::Vector3f> voxels;
  for (const VoxelPoint& v : modelCloud(model, pose)) voxels.emplace_back(v.x, v.y, v.z);
  CHECK(missingLimbs(DistanceField(voxels, test::gridOf(voxels)), pose) == 0u);
  // The left leg's voxels gone; the right leg is more than 5 cm from where the left is predicted.
  const LabelledCloud no_leg = modelCloud(model, pose, {BodyPart::LLowerLeg, BodyPart::LUpperLeg});
  voxels.clear();
  for (const VoxelPoint& v : no_leg) voxels.emplace_back(v.x, v.y, v.z);
  CHECK(missingLimbs(DistanceField(voxels, test::gridOf(voxels)), pose, 0.05) ==
        (1u << 2));  // the left leg only
}

TEST_CASE("a body tracked facing the wrong way is turned round once its knee bends", "[tracking]") {
  // The walk's frame with the most bent knee, and the tracker started on the same body facing the
  // other way (each left joint where its right one is): every voxel explained as well either way.
  double most = 0;
  const Skeleton pose = test::mostBentKnee(builtinMotion("walk", 60, 60).frames, &most);
  REQUIRE(most > 25);
  const Skeleton turned = mirrored(pose);
  const BodyModel model = BodyModel::fromSkeleton(pose);
  const LabelledCloud whole = modelCloud(model, pose);
  auto track = [&](bool facing_start) {
    TrackerOptions o;
    o.articulated.hinge_weight = 1e-3;
    o.facing_start = facing_start;
    HierarchicalTracker tracker(o);
    tracker.reset(turned, model);
    TrackResult r;
    for (int f = 0; f < 3; ++f) r = tracker.track(whole, test::gridOf(whole));
    return r;
  };
  // The knee's distance from its true place: about the hips' width while turned round.
  auto kneeOff = [&](const TrackResult& r) {
    return std::max((r.pose[Joint::LKnee] - pose[Joint::LKnee]).norm(),
                    (r.pose[Joint::RKnee] - pose[Joint::RKnee]).norm());
  };
  const TrackResult kept = track(false);
  REQUIRE(kept.ok);
  CHECK(kneeOff(kept) > 0.1);
  const TrackResult turned_back = track(true);
  REQUIRE(turned_back.ok);
  CAPTURE(kneeOff(kept), kneeOff(turned_back));
  CHECK(kneeOff(turned_back) < 0.03);
  CHECK((turned_back.pose[Joint::LShoulder] - pose[Joint::LShoulder]).norm() < 0.04);
}

TEST_CASE("torso_extension gives the tracker's torso the voxels below the pelvis", "[tracking]") {
  // A body whose torso reaches 12 cm below the pelvis joint, its arms by its sides, tracked from
  // its true pose and a model whose torso ends at the pelvis (as the initialisation gives it). The
  // pull down is the voxel term's, so it is measured at that term's full weight.
  const Skeleton pose = test::armsAtSides(builtinMotion("walk", 60, 60).frames[0], 8);
  BodyModel subject = BodyModel::fromSkeleton(pose);
  subject.cylinder(BodyPart::Torso).distal_extension = 0.12;
  const LabelledCloud whole = modelCloud(subject, pose);
  BodyModel start = subject;
  start.cylinder(BodyPart::Torso).distal_extension = 0.0;
  auto pelvisDrift = [&](double extension) {
    TrackerOptions o;
    o.torso_extension = extension;
    o.subject_model = false;
    o.articulated.voxel_weight = 1.0;
    HierarchicalTracker tracker(o);
    tracker.reset(pose, start);
    CHECK(tracker.model().cylinder(BodyPart::Torso).distal_extension == extension);
    TrackResult r;
    for (int f = 0; f < 3; ++f) r = tracker.track(whole, test::gridOf(whole));
    REQUIRE(r.ok);
    return (r.pose[Joint::Pelvis] - pose[Joint::Pelvis]).norm();
  };
  const double with = pelvisDrift(0.12), without = pelvisDrift(0.0);
  CAPTURE(with, without);
  CHECK(with < 0.01);
  CHECK(without > with + 0.003);
}

TEST_CASE("with subject_settle the subject model observes ever fewer frames", "[tracking]") {
  // The same body for 40 frames, every frame eligible: observed on every frame, or, with the
  // interval doubling after every 4 observations, on frames 1-4, 6-12 (every 2nd), 16-28 (4th), 36.
  const Skeleton pose = builtinMotion("walk", 60, 60).frames[10];
  const BodyModel model = BodyModel::fromSkeleton(pose);
  const LabelledCloud whole = modelCloud(model, pose);
  auto observed = [&](int settle) {
    TrackerOptions o;
    o.subject_every = 1;
    o.subject_settle = settle;
    HierarchicalTracker tracker(o);
    tracker.reset(pose, model);
    for (int f = 0; f < 40; ++f) REQUIRE(tracker.track(whole, test::gridOf(whole)).ok);
    return tracker.subject().observed();
  };
  CHECK(observed(0) == 40);
  CHECK(observed(4) == 13);
}

TEST_CASE("with the floor set, a body tracked from a sunk start rises; without, it sinks on",
          "[tracking]") {
  // The model's own voxels, but for the head's, standing on the floor (the volume's bottom, at
  // the lowest voxels), tracked one frame from the same pose sunk 5 cm: its shins' ends below the
  // floor, where there can be no voxels. Without the floor nothing holds the legs up there; with
  // it, the shins' points below the floor ask for voxels too.
  const Skeleton pose = test::armsAtSides(builtinMotion("walk", 60, 60).frames[0], 8);
  const BodyModel model = BodyModel::fromSkeleton(pose);
  const LabelledCloud voxels = modelCloud(model, pose, {BodyPart::Head});
  float floor_z = voxels.front().z;
  for (const VoxelPoint& v : voxels) floor_z = std::min(floor_z, v.z);
  const double kSink = 0.05;
  Skeleton sunk = pose;
  for (int j = 0; j < kNumJoints; ++j) sunk.position[j].z() -= kSink;
  auto drop = [&](bool floor) {
    TrackerOptions o;
    o.subject_model = false;
    o.articulated.floor = floor;
    o.articulated.volume.min = Eigen::Vector3d(-3, -3, floor_z - 0.01);
    o.articulated.volume.max = Eigen::Vector3d(3, 3, 2.5);
    HierarchicalTracker tracker(o);
    tracker.reset(sunk, model);
    const TrackResult r = tracker.track(voxels, test::gridOf(voxels));
    REQUIRE(r.ok);
    return pose[Joint::Pelvis].z() - r.pose[Joint::Pelvis].z();
  };
  const double held = drop(true), free = drop(false);
  CAPTURE(held, free);
  CHECK(held < kSink - 0.015);
  CHECK(free > kSink);
}

TEST_CASE("the hanging start hangs the free arms along the torso, each bone's length kept",
          "[tracking]") {
  // A pose with both arms raised, the left one held (bit 0 of the held chains).
  Skeleton pose = builtinMotion("combo", 120, 60).frames[0];
  const Eigen::Vector3d down = (pose[Joint::Pelvis] - pose[Joint::Neck]).normalized();
  for (const auto& [sh, el, wr] :
       {std::make_tuple(Joint::LShoulder, Joint::LElbow, Joint::LWrist),
        std::make_tuple(Joint::RShoulder, Joint::RElbow, Joint::RWrist)}) {
    pose.set(el, pose[sh] - 0.3 * down);
    pose.set(wr, pose[el] - 0.25 * down);
  }
  const Skeleton hung = hangingArms(pose, 0b01);
  CHECK((hung[Joint::LWrist] - pose[Joint::LWrist]).norm() < 1e-12);
  CHECK((hung[Joint::LElbow] - pose[Joint::LElbow]).norm() < 1e-12);
  CHECK(angleBetween(hung[Joint::RElbow] - hung[Joint::RShoulder], down) < 1e-6);
  CHECK(angleBetween(hung[Joint::RWrist] - hung[Joint::RElbow], down) < 1e-6);
  CHECK(hung.boneLength(Joint::RElbow) == Approx(0.3));
  CHECK(hung.boneLength(Joint::RWrist) == Approx(0.25));
  for (Joint j : {Joint::Head, Joint::Neck, Joint::Pelvis, Joint::LKnee, Joint::RShoulder})
    CHECK((hung[j] - pose[j]).norm() < 1e-12);
}

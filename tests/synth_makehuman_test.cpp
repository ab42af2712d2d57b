// The MakeHuman body: assets, shape, retargeting (by directions and by names), skinning, rendering.
// Every case needs ../shared/data/body and skips with a message when it is absent.

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "scene.h"
#include "voxcap/core/error.h"
#include "voxcap/io/dataset.h"
#include "voxcap/motion/bvh.h"
#include "voxcap/motion/motion.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/synth/generator.h"
#include "voxcap/synth/makehuman.h"
#include "voxcap/synth/mesh_renderer.h"
#include "voxcap/synth/rig_presets.h"

using namespace voxcap;

namespace {

std::string assets() { return test::sharedDir().empty() ? "" : test::sharedDir() + "/data/body"; }

#define SKIP_WITHOUT_ASSETS()                                   \
  if (assets().empty()) {                                       \
    WARN("skipped: ../shared/data/body (MakeHuman) is absent"); \
    return;                                                     \
  }

const MakeHumanBody& averageBody() {
  static const MakeHumanBody body = loadMakeHuman(assets());
  return body;
}

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

// The subject's left (up x facing) as the posed skin shows it: facing from the head centre to the
// tip of the nose (the rest mesh's most forward head vertex).
Eigen::Vector3d subjectLeft(const MakeHumanBody& body, const RigPose& pose) {
  std::size_t nose = 0;
  for (std::size_t v = 0; v < body.rest_vertices.size(); ++v)
    if (body.vertex_part[v] == BodyPart::Head &&
        (body.vertex_part[nose] != BodyPart::Head ||
         body.rest_vertices[v].y() < body.rest_vertices[nose].y()))
      nose = v;
  std::vector<Eigen::Vector3d> skin_now;
  skin(body, pose, skin_now);
  const Eigen::Vector3d facing = skin_now[nose] - rigJoints(body, pose)[Joint::Head];
  return Eigen::Vector3d::UnitZ().cross(Eigen::Vector3d(facing.x(), facing.y(), 0).normalized());
}

const std::pair<Joint, Joint> kLimbs[] = {
    {Joint::LShoulder, Joint::LElbow}, {Joint::LElbow, Joint::LWrist},
    {Joint::RShoulder, Joint::RElbow}, {Joint::RElbow, Joint::RWrist},
    {Joint::LHip, Joint::LKnee},       {Joint::LKnee, Joint::LAnkle},
    {Joint::RHip, Joint::RKnee},       {Joint::RKnee, Joint::RAnkle},
};

double jointsInsideSilhouettes(const Dataset& ds, int* cases) {
  int inside = 0;
  *cases = 0;
  for (const PoseRow& row : ds.truth()) {
    const FrameSet f = ds.frame(row.frame);
    for (int c = 0; c < f.cameraCount(); ++c) {
      const cv::Mat& m = f.silhouette(c);
      const Camera& cam = ds.rig().cameras[c];
      for (int j = 0; j < kNumJoints; ++j) {
        const auto p = cam.project(row.pose.position[j]);
        if (m.empty() || !p || !cam.inImage(*p)) continue;
        ++*cases;
        inside += m.at<uchar>(static_cast<int>(p->y()), static_cast<int>(p->x())) > 0;
      }
    }
  }
  return *cases ? static_cast<double>(inside) / *cases : 0.0;
}

}  // namespace

TEST_CASE("the MakeHuman body loads in world Z-up metres, facing -Y, left at +X",
          "[synth][makehuman][shared]") {
  SKIP_WITHOUT_ASSETS();
  const MakeHumanBody& body = averageBody();
  CHECK(body.rest_vertices.size() == 13380);  // the README's "body" group, helpers dropped
  CHECK(body.triangles.size() > 20000);
  CHECK(body.bones.size() == 31);
  CHECK(body.bones[0].name == "Hips");
  CHECK(body.height() == Approx(1.67).margin(0.03));
  const Skeleton rest = rigJoints(body, restPose(body));
  CHECK(rest[Joint::LShoulder].x() > rest[Joint::RShoulder].x() + 0.25);
  CHECK(rest[Joint::LHip].x() > rest[Joint::RHip].x());
  const Eigen::Vector3d toe = body.bones[body.boneIndex("LeftToeBase")].head_rest;
  CHECK(toe.y() < rest[Joint::LAnkle].y() - 0.05);  // the toes point to -Y
  CHECK(rest[Joint::Head].z() > rest[Joint::Neck].z());
  CHECK(rest[Joint::LAnkle].z() == Approx(0.07).margin(0.03));
  // A-pose: the wrists hang about 45 degrees below the shoulders.
  const double arm =
      angleDeg(rest[Joint::LWrist] - rest[Joint::LShoulder], Eigen::Vector3d::UnitX());
  CHECK(arm > 30);
  CHECK(arm < 60);
  // Every tracker part has skin, and it sits around its own bones.
  std::array<Eigen::Vector3d, kNumParts + 1> sum;
  std::array<int, kNumParts + 1> count{};
  sum.fill(Eigen::Vector3d::Zero());
  for (std::size_t v = 0; v < body.rest_vertices.size(); ++v) {
    sum[idx(body.vertex_part[v])] += body.rest_vertices[v];
    ++count[idx(body.vertex_part[v])];
  }
  for (int p = 1; p <= kNumParts; ++p) CHECK(count[p] > 100);
  CHECK((sum[idx(BodyPart::Head)] / count[idx(BodyPart::Head)]).z() > rest[Joint::Neck].z());
  CHECK((sum[idx(BodyPart::LUpperLeg)] / count[idx(BodyPart::LUpperLeg)]).x() > 0.03);
  CHECK((sum[idx(BodyPart::RLowerArm)] / count[idx(BodyPart::RLowerArm)]).x() < -0.2);
}

TEST_CASE("the MakeHuman head joint is the centre of the head, midway between the ears",
          "[synth][makehuman][shared]") {
  // dataset-format.md: `head` is the centre of the head. From the crown down to the ear canals is
  // about 13 cm on an adult, to the eyes 11-12; the Head bone's midpoint (until session 10) lay 8
  // cm below the crown.
  SKIP_WITHOUT_ASSETS();
  const MakeHumanBody& body = averageBody();
  const Skeleton rest = rigJoints(body, restPose(body));
  double crown = -1e9;
  for (const Eigen::Vector3d& v : body.rest_vertices) crown = std::max(crown, v.z());
  CAPTURE(crown - rest[Joint::Head].z());
  CHECK(crown - rest[Joint::Head].z() > 0.10);
  CHECK(crown - rest[Joint::Head].z() < 0.14);
  // Midway between the ears: on the head's left-right middle, inside the skull.
  double lo = 1e9, hi = -1e9;
  for (std::size_t v = 0; v < body.rest_vertices.size(); ++v)
    if (body.vertex_part[v] == BodyPart::Head &&
        std::fabs(body.rest_vertices[v].z() - rest[Joint::Head].z()) < 0.01)
      lo = std::min(lo, body.rest_vertices[v].x()), hi = std::max(hi, body.rest_vertices[v].x());
  CHECK(rest[Joint::Head].x() == Approx(0.5 * (lo + hi)).margin(0.01));
}

TEST_CASE("MakeHuman shape targets change the body as their names say",
          "[synth][makehuman][shared]") {
  SKIP_WITHOUT_ASSETS();
  auto waist =
      [](const MakeHumanBody& b) {  // mean horizontal distance of belly-height skin from the axis
        const Skeleton rest = rigJoints(b, restPose(b));
        const double z = rest[Joint::Pelvis].z() + 0.15;
        double sum = 0;
        int n = 0;
        for (std::size_t v = 0; v < b.rest_vertices.size(); ++v)
          if (b.vertex_part[v] == BodyPart::Torso && std::abs(b.rest_vertices[v].z() - z) < 0.02)
            sum += b.rest_vertices[v].head<2>().norm(), ++n;
        return sum / n;
      };
  MakeHumanShape thin, heavy, tall;
  thin.weight = 0;
  heavy.weight = 1;
  tall.height = 1.85;
  CHECK(waist(loadMakeHuman(assets(), heavy)) > 1.1 * waist(loadMakeHuman(assets(), thin)));
  CHECK(loadMakeHuman(assets(), tall).height() == Approx(1.85).margin(1e-6));
  CHECK(parseMakeHumanShape("gender=1,weight=0.7").gender == 1.0);
  CHECK_THROWS_WITH(parseMakeHumanShape("muscle=0.9"), Catch::Contains("muscle=0..0.5"));
  CHECK_THROWS_WITH(parseMakeHumanShape("size=3"), Catch::Contains("valid: gender"));
  CHECK_THROWS_WITH(loadMakeHuman("/nonexistent"), Catch::Contains("/nonexistent/base.obj"));
}

TEST_CASE("retargeting by directions points every MakeHuman limb along the motion's",
          "[synth][makehuman][shared]") {
  SKIP_WITHOUT_ASSETS();
  const MakeHumanBody& body = averageBody();
  const Motion motion = builtinMotion("combo", 600, 60);
  double worst = 0;
  int left_ok = 0, frames = 0;
  for (int f = 0; f < motion.frameCount(); f += 25) {
    const Skeleton& target = motion.frames[f];
    const RigPose pose = retargetByDirections(body, target, 1.0);
    const Skeleton posed = rigJoints(body, pose);
    for (const auto& [a, b] : kLimbs)
      worst = std::max(worst, angleDeg(posed[b] - posed[a], target[b] - target[a]));
    worst = std::max(worst, angleDeg(posed[Joint::Head] - posed[Joint::Neck],
                                     target[Joint::Head] - target[Joint::Neck]));
    CHECK((posed[Joint::Pelvis] - target[Joint::Pelvis]).norm() < 1e-9);
    ++frames;
    left_ok += (posed[Joint::LShoulder] - posed[Joint::RShoulder]).dot(subjectLeft(body, pose)) > 0;
  }
  CHECK(worst < 1.0);
  CHECK(left_ok == frames);

  // A translated rest skeleton moves every vertex by the same translation.
  Skeleton shifted = rigJoints(body, restPose(body));
  for (auto& p : shifted.position) p += Eigen::Vector3d(1, 2, 0);
  std::vector<Eigen::Vector3d> v;
  skin(body, retargetByDirections(body, shifted, 1.0), v);
  double err = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    err = std::max(err, (v[i] - body.rest_vertices[i] - Eigen::Vector3d(1, 2, 0)).norm());
  CHECK(err < 1e-5);  // float skin weights
}

TEST_CASE("retargeting a Motionbuilder clip by names follows the clip's own bones",
          "[synth][makehuman][shared]") {
  SKIP_WITHOUT_ASSETS();
  const MakeHumanBody& body = averageBody();
  const BvhClip clip = readBvh(test::sharedDir() + "/data/mocap/cmu_mbfriendly/12_03.bvh");
  REQUIRE(rigNamesMatch(body, clip));
  const BvhClip daz = readBvh(test::sharedDir() + "/data/mocap/cmu_dazfriendly/02_01.bvh");
  CHECK_FALSE(rigNamesMatch(body, daz));
  const Eigen::Matrix3d to_world = bvhAxesToWorld() * guessMetresPerUnit(clip);
  double worst = 0;
  int left_ok = 0, frames = 0;
  for (int f = 1; f < clip.frameCount(); f += 40) {
    const RigPose pose = retargetByNames(body, clip, f, to_world, 1.0);
    const Skeleton posed = rigJoints(body, pose);
    Skeleton truth = bvhFrameJoints(clip, f);
    for (auto& p : truth.position) p = to_world * p;
    for (const auto& [a, b] : kLimbs)
      worst = std::max(worst, angleDeg(posed[b] - posed[a], truth[b] - truth[a]));
    // The twist comes from the clip: the knee bends forward, the way the foot points.
    const Eigen::Vector3d thigh = posed[Joint::LKnee] - posed[Joint::LHip],
                          shin = posed[Joint::LAnkle] - posed[Joint::LKnee];
    const Eigen::Vector3d toe =
        pose.head[body.boneIndex("LeftToeBase")] - pose.head[body.boneIndex("LeftFoot")];
    if (angleDeg(thigh, shin) > 15)
      CHECK(thigh.cross(shin).dot(toe.cross(Eigen::Vector3d::UnitZ())) < 0);
    ++frames;
    left_ok += (posed[Joint::LShoulder] - posed[Joint::RShoulder]).dot(subjectLeft(body, pose)) > 0;
  }
  CHECK(worst < 1.0);
  CHECK(left_ok == frames);
}

TEST_CASE("MakeHuman datasets: every truth joint inside its silhouettes, labels on their joints",
          "[synth][makehuman][shared]") {
  SKIP_WITHOUT_ASSETS();
  for (const char* motion :
       {"builtin:combo", "cmu_mbfriendly/12_03.bvh", "cmu_dazfriendly/02_01.bvh"}) {
    INFO(motion);
    test::TempDir dir;
    SynthOptions o;
    o.motion = std::string(motion).rfind("builtin:", 0) == 0
                   ? motion
                   : test::sharedDir() + "/data/mocap/" + motion;
    o.body = "makehuman:weight=0.7";
    o.body_assets = assets();
    o.frames = 40;
    o.out = dir.file("ds");
    const SynthSummary s = generateDataset(o);
    CHECK(s.frames == 40);
    auto ds = Dataset::open(o.out);
    CHECK(ds->rig().subject_height == Approx(1.67).margin(0.03));
    int cases = 0;
    CHECK(jointsInsideSilhouettes(*ds, &cases) >= 0.99);
    CHECK(cases > 40 * 4 * 14);
    // Standing on the floor: the lower ankle is near its rest height in most frames.
    int grounded = 0;
    for (const PoseRow& row : ds->truth())
      grounded += std::min(row.pose[Joint::LAnkle].z(), row.pose[Joint::RAnkle].z()) < 0.12;
    CHECK(grounded >= 30);
  }

  // The rendered part labels: the head and pelvis joints see their own part.
  const MakeHumanBody& body = averageBody();
  const Rig rig = rigPreset("he4");
  const Motion m = builtinMotion("gestures", 240, 60);
  MeshRenderer r(rig.cameras[0]);
  int right = 0, cases = 0;
  std::vector<Eigen::Vector3d> v;
  for (int f = 0; f < 240; f += 20) {
    const RigPose pose = retargetByDirections(body, m.frames[f], 1.0);
    skin(body, pose, v);
    cv::Mat mask, labels;
    r.render({v, body.triangles, body.vertex_part}, mask, &labels);
    const Skeleton truth = rigJoints(body, pose);
    for (const auto& [j, part] :
         {std::pair{Joint::Head, BodyPart::Head}, std::pair{Joint::Pelvis, BodyPart::Torso}}) {
      const auto p = rig.cameras[0].project(truth[j]);
      ++cases;
      right += labels.at<uchar>(static_cast<int>(p->y()), static_cast<int>(p->x())) == idx(part);
    }
  }
  CHECK(right >= cases - 1);
}

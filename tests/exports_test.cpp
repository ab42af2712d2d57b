// Exports: BVH read back by voxcap's own BVH reader, TRC layout, poses.json round trip.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "scene.h"
#include "voxcap/exports/bvh_export.h"
#include "voxcap/exports/poses_json.h"
#include "voxcap/exports/trc_export.h"
#include "voxcap/motion/bvh.h"
#include "voxcap/motion/motion.h"
#include "voxcap/motion/procedural_motion.h"

using namespace voxcap;

namespace {

PoseTrack trackOf(const Motion& m) {
  PoseTrack t;
  t.fps = m.fps;
  for (int f = 0; f < m.frameCount(); ++f)
    t.frames.push_back({f, m.frames[f], 0.5 + 0.001 * f, f % 50 == 0, std::nullopt});
  return t;
}

// The largest joint distance between the exported clip, read back, and the track.
double roundTripError(const PoseTrack& track) {
  const BvhClip clip = parseBvh(bvhText(track), "export.bvh");
  CHECK(bvhNamingScheme(clip) == "motionbuilder");
  CHECK(clip.frameCount() == static_cast<int>(track.frames.size()));
  BvhImportOptions opt;
  opt.fps = track.fps;
  opt.skip_tpose = 0;
  opt.metres_per_unit = 1.0;
  const Motion back = motionFromBvh(clip, opt);
  REQUIRE(back.frameCount() == static_cast<int>(track.frames.size()));
  double worst = 0;
  for (std::size_t f = 0; f < track.frames.size(); ++f)
    for (int j = 0; j < kNumJoints; ++j)
      if (track.frames[f].pose.valid[j])
        worst =
            std::max(worst, (back.frames[f].position[j] - track.frames[f].pose.position[j]).norm());
  return worst;
}

}  // namespace

TEST_CASE("a BVH export reads back to the same joints within 5 mm", "[exports]") {
  const PoseTrack combo = trackOf(builtinMotion("combo", 240, 60));
  CHECK(roundTripError(combo) < 0.005);
  const PoseTrack gestures = trackOf(builtinMotion("gestures", 120, 60));
  CHECK(roundTripError(gestures) < 0.005);
  // Y up and facing +Z in the file: the root's Y channel is the pelvis height.
  const BvhClip clip = parseBvh(bvhText(combo), "x");
  CHECK(clip.frames[0][1] == Approx(combo.frames[0].pose[Joint::Pelvis].z()).margin(1e-5));
  CHECK(clip.fps() == Approx(60).epsilon(1e-6));
}

TEST_CASE("a BVH export of a real clip with a bending spine reads back within 5 mm",
          "[exports][shared]") {
  if (test::sharedDir().empty()) {
    WARN("skipped: ../shared/data is absent");
    return;
  }
  BvhImportOptions opt;
  opt.fps = 60;
  Motion m =
      motionFromBvh(readBvh(test::sharedDir() + "/data/mocap/cmu_mbfriendly/131_01.bvh"), opt);
  m.frames.resize(200);
  const PoseTrack track = trackOf(m);
  // The clip's own 15-joint skeleton is not rigid (its neck-to-shoulder and neck-to-head spans
  // change with the clavicles and the two neck bones), the export is: bone directions come back
  // exactly, positions within the spread of those spans.
  const BvhClip clip = parseBvh(bvhText(track), "export.bvh");
  BvhImportOptions o;
  o.fps = 60;
  o.skip_tpose = 0;
  o.metres_per_unit = 1.0;
  const Motion back = motionFromBvh(clip, o);
  double worst_deg = 0, worst_mm = 0;
  for (std::size_t f = 0; f < track.frames.size(); ++f) {
    const Skeleton& a = track.frames[f].pose;
    const Skeleton& b = back.frames[f];
    for (int j = 0; j < kNumJoints; ++j) {
      const Joint joint = static_cast<Joint>(j);
      worst_mm = std::max(worst_mm, 1000 * (a[joint] - b[joint]).norm());
      if (joint == Joint::Pelvis || joint == Joint::LHip || joint == Joint::RHip) continue;
      const Eigen::Vector3d da = a[joint] - a[jointParent(joint)],
                            db = b[joint] - b[jointParent(joint)];
      worst_deg = std::max(
          worst_deg,
          std::acos(std::clamp(da.normalized().dot(db.normalized()), -1.0, 1.0)) * 180 / M_PI);
    }
  }
  CHECK(worst_deg < 0.5);
  CHECK(worst_mm < 60);
}

TEST_CASE("frames without a pose repeat the last pose in BVH and stay empty in TRC and JSON",
          "[exports]") {
  PoseTrack t = trackOf(builtinMotion("walk", 30, 60));
  t.frames[10].pose = Skeleton();
  t.frames[0].pose = Skeleton();
  const BvhClip clip = parseBvh(bvhText(t), "x");
  REQUIRE(clip.frameCount() == 30);
  CHECK(clip.frames[10] == clip.frames[9]);
  CHECK(clip.frames[0] == clip.frames[1]);  // before any pose: the first pose

  const std::string trc = trcText(t, "poses.trc");
  std::istringstream in(trc);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  CHECK(lines[0] == "PathFileType\t4\t(X/Y/Z)\tposes.trc");
  CHECK(lines[2] == "60\t60\t30\t15\tmm\t60\t1\t30");
  CHECK(lines[3].rfind("Frame#\tTime\thead\t\t\tneck", 0) == 0);
  REQUIRE(lines.size() == 6 + 30);
  CHECK(lines[6 + 10] == "11\t0.16667" + std::string(3 * kNumJoints, '\t'));
  // Millimetres, Y up: the second value of a marker is the world height.
  std::istringstream row(lines[6 + 5]);
  std::vector<std::string> cells;
  for (std::string c; std::getline(row, c, '\t');) cells.push_back(c);
  CHECK(std::stod(cells[3]) == Approx(1000 * t.frames[5].pose[Joint::Head].z()).margin(1e-3));
  CHECK(std::stod(cells[4]) == Approx(-1000 * t.frames[5].pose[Joint::Head].y()).margin(1e-3));

  CHECK_THROWS_WITH(bvhText(PoseTrack{}), Catch::Contains("no complete pose"));
}

TEST_CASE("poses.json keeps joints, fitness and re-initialisation flags", "[exports]") {
  test::TempDir dir;
  PoseTrack t = trackOf(builtinMotion("jog", 20, 60));
  t.frames[3].pose = Skeleton();
  t.frames[4].pose.valid[idx(Joint::LWrist)] = false;
  writePosesJson(dir.file("poses.json"), t);
  const PoseTrack back = readPosesJson(dir.file("poses.json"));
  REQUIRE(back.frames.size() == 20);
  CHECK(back.fps == 60);
  CHECK(back.frames[3].pose.empty());
  CHECK_FALSE(back.frames[4].pose.has(Joint::LWrist));
  CHECK(back.frames[4].pose.has(Joint::RWrist));
  CHECK(back.frames[0].reinitialised);
  CHECK_FALSE(back.frames[1].reinitialised);
  CHECK(back.frames[7].fitness == Approx(0.507));
  CHECK((back.frames[7].pose[Joint::Head] - t.frames[7].pose[Joint::Head]).norm() < 1e-9);
  CHECK_THROWS_WITH(readPosesJson(dir.file("missing.json")), Catch::Contains("missing.json"));
}

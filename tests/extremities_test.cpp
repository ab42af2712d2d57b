#include <catch2/catch.hpp>
#include <algorithm>
#include <fstream>
#include <sstream>
#include <cmath>
#include <tuple>

#include "carved_body.h"
#include "poses.h"
#include "scene.h"
#include "voxcap/detection/detection_csv.h"
#include "voxcap/detection/extremities.h"
#include "voxcap/init/initializer.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/synth/rig_presets.h"

using namespace voxcap;

namespace {

// The largest distance from a truth joint to the detected joint matched to it: the head to the
// head, each wrist and each ankle to the nearer of the two detected (left from right is not
// decided by detection; the pair is matched the better way round).
double worstMiss(const BodyDetection& d, const Skeleton& truth) {
  std::vector<Eigen::Vector3d> hands, feet;
  for (const Extremity& e : d.extremities)
    if (e.kind == ExtremityKind::Hand)
      hands.push_back(e.joint);
    else if (e.kind == ExtremityKind::Foot)
      feet.push_back(e.joint);
  REQUIRE(hands.size() == 2);
  REQUIRE(feet.size() == 2);
  auto pair = [](const std::vector<Eigen::Vector3d>& found, const Eigen::Vector3d& a,
                 const Eigen::Vector3d& b) {
    const double straight = std::max((found[0] - a).norm(), (found[1] - b).norm());
    const double crossed = std::max((found[0] - b).norm(), (found[1] - a).norm());
    return std::min(straight, crossed);
  };
  const Extremity* head = d.first(ExtremityKind::Head);
  REQUIRE(head);
  return std::max({(head->joint - truth[Joint::Head]).norm(),
                   pair(hands, truth[Joint::LWrist], truth[Joint::RWrist]),
                   pair(feet, truth[Joint::LAnkle], truth[Joint::RAnkle])});
}

}  // namespace

TEST_CASE("the extremities of a carved body are found in poses the paper's start refuses",
          "[detection]") {
  const Rig rig = rigPreset("he4");
  const test::CarvedBody carver(rig);
  const Skeleton standing = builtinMotion("combo", 120, 60).frames[0];
  const Motion jog = builtinMotion("jog", 120, 60);
  struct Case {
    const char* name;
    Skeleton pose;
  };
  const std::vector<Case> cases = {
      {"arms at the sides", test::armsAtSides(standing, 12)},
      {"feet together", test::feetTogether(standing, 0.14)},
      {"arms at the sides, feet together",
       test::feetTogether(test::armsAtSides(standing, 12), 0.14)},
      {"a crouch", test::squat(standing, 0.25)},
      {"a run, mid-stride", jog.frames[20]},
      {"a run, legs crossing", jog.frames[35]},
  };
  test::TempDir dir;
  InitOptions init_options;
  init_options.grid = carver.grid();
  const Initializer paper(rig, init_options, dir.path());
  int refused = 0;
  for (const Case& c : cases) {
    SilhouetteSet sil;
    sil.masks = carver.silhouettes(c.pose);
    const InitResult start = paper.run(sil);
    refused += !start.ok;
    const LabelledCloud cloud = carver.carve(c.pose);
    const BodyDetection d = detectExtremities(cloud, carver.grid());
    CAPTURE(c.name, d.reason);
    REQUIRE(d.ok);
    const double miss = worstMiss(d, c.pose);
    CAPTURE(miss);
    CHECK(miss < 0.08);
    // The torso's axis points from the core towards the head.
    CHECK(d.up.dot((c.pose[Joint::Neck] - c.pose[Joint::Pelvis]).normalized()) > std::cos(0.5));
  }
  // Most of these the paper's Sec. 3 start refuses (arms at the sides of 12 degrees and the run's
  // crossing legs it takes).
  CHECK(refused >= 4);
}

TEST_CASE("too small a volume is no body", "[detection]") {
  LabelledCloud blob;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k)
        blob.push_back(VoxelPoint(0.02f * i + 0.01f, 0.02f * j + 0.01f, 0.02f * k + 0.01f));
  const BodyDetection d = detectExtremities(blob, test::gridOf(blob));
  CHECK_FALSE(d.ok);
  CHECK_THAT(d.reason, Catch::Contains("125 voxels"));
}

TEST_CASE("a detection written as CSV holds each extremity and the core, and a bad path is named",
          "[detection]") {
  BodyDetection d;
  d.ok = true;
  d.core = Eigen::Vector3d(0.1, 0.2, 0.9);
  d.up = Eigen::Vector3d(0, 0, 1);
  Extremity head;
  head.kind = ExtremityKind::Head;
  head.joint = Eigen::Vector3d(0.1, 0.2, 1.6);
  head.tip = Eigen::Vector3d(0.1, 0.2, 1.7);
  head.geodesic = 0.8;
  Extremity foot = head;
  foot.kind = ExtremityKind::Foot;
  foot.joint = Eigen::Vector3d(0.3, 0.2, 0.05);
  d.extremities = {head, foot};
  test::TempDir dir;
  const std::string path = dir.file("d.csv");
  writeDetectionCsv(d, path);
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  REQUIRE(lines.size() == 4);
  CHECK(lines[0] == "kind,x,y,z,tip_x,tip_y,tip_z,geodesic");
  CHECK(lines[1] == "head,0.1,0.2,1.6,0.1,0.2,1.7,0.8");
  CHECK(lines[2].rfind("foot,0.3,0.2,0.05,", 0) == 0);
  CHECK(lines[3] == "core,0.1,0.2,0.9,0,0,1,0");
  CHECK_THROWS_WITH(writeDetectionCsv(d, dir.file("no/such/folder/d.csv")),
                    Catch::Contains("no/such/folder/d.csv"));
}

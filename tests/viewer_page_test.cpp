// The report's 3D view on the C++ side: the thinned hulls, their budget, and the page's data
// (joints as joints.csv has them, truth, errors, frusta). tests/report_viewer_test.py drives the
// page itself in Chromium.

#include <catch2/catch.hpp>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <sstream>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "scene.h"
#include "voxcap/io/joints_csv.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/report/hull_recorder.h"
#include "voxcap/report/run_report.h"
#include "voxcap/report/viewer_page.h"
#include "voxcap/synth/generator.h"

using namespace voxcap;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A classified ball of voxels: Surface where a 6-neighbour is outside, Interior otherwise.
CloudPayload ball(double radius, double voxel) {
  CloudPayload c;
  c.grid = VoxelGrid(Box3d{Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 2)}, voxel);
  c.cloud.reset(new LabelledCloud);
  const Eigen::Vector3d centre(0, 0, 1);
  auto inside = [&](int i, int j, int k) {
    return (c.grid.centre(i, j, k) - centre).norm() <= radius;
  };
  const int n = static_cast<int>(2 / voxel);
  for (int i = 1; i < n - 1; ++i)
    for (int j = 1; j < n - 1; ++j)
      for (int k = 1; k < n - 1; ++k) {
        if (!inside(i, j, k)) continue;
        const Eigen::Vector3d p = c.grid.centre(i, j, k);
        VoxelPoint v(p.x(), p.y(), p.z());
        const bool surface = !inside(i + 1, j, k) || !inside(i - 1, j, k) || !inside(i, j + 1, k) ||
                             !inside(i, j - 1, k) || !inside(i, j, k + 1) || !inside(i, j, k - 1);
        v.voxel_class =
            static_cast<std::uint8_t>(surface ? VoxelClass::Surface : VoxelClass::Interior);
        c.cloud->push_back(v);
      }
  return c;
}

std::vector<unsigned char> unbase64(const std::string& s) {
  std::vector<unsigned char> out;
  unsigned v = 0;
  int bits = 0;
  for (char ch : s) {
    const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* at = std::strchr(table, ch);
    if (ch == '=' || !at) break;
    v = v << 6 | static_cast<unsigned>(at - table);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>(v >> bits & 0xFF));
    }
  }
  return out;
}

json parseData(const std::string& js) {
  const std::string prefix = "window.VOXCAP_VIEWER = ";
  REQUIRE(js.rfind(prefix, 0) == 0);
  return json::parse(js.substr(prefix.size(), js.rfind(';') - prefix.size()));
}

// Sets an environment variable for one scope.
struct ScopedEnv {
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() { old_ ? (void)setenv(name_, old_->c_str(), 1) : (void)unsetenv(name_); }
  const char* name_;
  std::optional<std::string> old_;
};

}  // namespace

TEST_CASE("a hull is thinned to its surface and to the point cap", "[viewer]") {
  const CloudPayload c = ball(0.4, 0.01);  // about 20000 surface voxels
  std::size_t surface = 0;
  for (const VoxelPoint& p : *c.cloud) surface += p.voxel_class == 1;
  REQUIRE(surface > 10000);
  const FrameHull h = thinHull(7, c, 2000);
  CHECK(h.frame == 7);
  CHECK(h.points.size() <= 2000);
  CHECK(h.points.size() > 2000 / 4);  // the smallest block that fits, not a much larger one
  CHECK(h.point_size > 0.01);
  for (const Eigen::Vector3f& p : h.points)  // surface voxels only: none deep inside
    CHECK((p.cast<double>() - Eigen::Vector3d(0, 0, 1)).norm() > 0.4 - 0.03);
  // Under the cap, every surface voxel is kept at the voxel size.
  const CloudPayload small = ball(0.1, 0.02);
  std::size_t small_surface = 0;
  for (const VoxelPoint& p : *small.cloud) small_surface += p.voxel_class == 1;
  const FrameHull all = thinHull(0, small, 2000);
  CHECK(all.points.size() == small_surface);
  CHECK(all.point_size == Approx(0.02));
}

TEST_CASE("the hull recorder spreads its byte budget over the run's frames", "[viewer]") {
  HullRecorderOptions o;
  o.max_points = 100;
  o.budget_bytes = 100 * 8 * 50;  // fits 50 full hulls
  CHECK(HullRecorder(50, o).every() == 1);
  CHECK(HullRecorder(51, o).every() == 2);
  HullRecorder r(500, o);
  REQUIRE(r.every() == 10);
  const CloudPayload c = ball(0.1, 0.02);
  test::TempDir dir;
  SynthOptions synth;
  synth.frames = 1;
  synth.rig = "tri3";
  synth.out = dir.file("ds");
  generateDataset(synth);
  const auto dataset = Dataset::open(synth.out);
  for (int f = 0; f < 500; ++f) {
    FrameContext context(dataset->frame(0));
    if (f != 20) context.latest.insert_or_assign(PayloadType::Cloud, Payload(c));  // 20: no cloud
    r.observe(100 + f, context);
  }
  REQUIRE(r.hulls().size() == 49);
  CHECK(r.hulls().front().frame == 100);
  CHECK(r.hulls()[1].frame == 110);
  CHECK(r.hulls()[2].frame == 130);
  for (const FrameHull& h : r.hulls()) CHECK(h.points.size() <= 100);
}

TEST_CASE("the viewer's data carries joints.csv's joints, the truth, the errors and the cameras",
          "[viewer]") {
  const Rig rig = test::ringRig(3, 4.0, 1.5, 320, 240);
  const auto motion = builtinMotion("walk", 5, 60).frames;
  PoseTrack track;
  track.fps = 50;
  for (int f = 0; f < 5; ++f) {
    Skeleton s = motion[f];
    s.position[idx(Joint::Head)] += Eigen::Vector3d(1e-7, 0.0123456789, 0);  // more digits than csv
    if (f == 2) s = Skeleton();                                              // no pose
    if (f == 3) s.valid[idx(Joint::LWrist)] = false;
    track.frames.push_back({10 + f, s, 0.9, false, std::nullopt});
  }
  std::vector<PoseRow> truth;
  for (int f = 0; f < 5; ++f) truth.push_back({10 + f, motion[f]});
  std::vector<PoseRow> estimate;
  for (const PoseRecord& r : track.frames) estimate.push_back({r.frame, r.pose});
  const EvalResult eval = evaluatePoses(truth, estimate);
  const CloudPayload c = ball(0.2, 0.02);
  const std::vector<FrameHull> hulls{thinHull(10, c, 2000), thinHull(13, c, 2000)};
  ViewerInputs in;
  in.rig = &rig;
  in.poses = &track;
  in.truth = truth;
  in.eval = &eval;
  in.hulls = &hulls;
  const json d = parseData(viewerDataJs(in));

  CHECK(d["fps"] == 50);
  REQUIRE(d["frames"] == json({10, 11, 12, 13, 14}));
  REQUIRE(d["poses"].size() == 5);
  CHECK(d["poses"][2].is_null());
  for (int f : {0, 1, 3, 4}) {
    const std::string row = jointsCsvRow(10 + f, track.frames[f].pose);
    std::vector<std::string> cells;
    std::stringstream ss(row);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    cells.resize(1 + 3 * kNumJoints);
    for (int k = 0; k < 3 * kNumJoints; ++k) {
      const json& v = d["poses"][f][k];
      if (cells[1 + k].empty())
        CHECK(v.is_null());
      else
        CHECK(v.get<double>() == std::stod(cells[1 + k]));  // the same number, not nearly
    }
  }
  CHECK(d["poses"][3][3 * idx(Joint::LWrist)].is_null());
  CHECK(d["truth"][0][3 * idx(Joint::Pelvis) + 2].get<double>() ==
        Approx(motion[0][Joint::Pelvis].z()).margin(1e-6));
  CHECK(d["error_mm"][2].is_null());
  CHECK(d["error_mm"][1].get<double>() == Approx(eval.frames[1].mean_mm).margin(0.05));
  // Bones: the kinematic tree's 14 edges, parent first.
  REQUIRE(d["bones"].size() == kNumJoints - 1);
  for (const json& b : d["bones"])
    CHECK(idx(jointParent(static_cast<Joint>(b[1].get<int>()))) == b[0].get<int>());

  // Each frustum's corners are on the rays through the image's corners.
  REQUIRE(d["cameras"].size() == 3);
  for (int k = 0; k < 3; ++k) {
    const Camera& cam = rig.cameras[k];
    const json& jc = d["cameras"][k];
    CHECK(jc["name"] == cam.name);
    const Eigen::Vector2d expected[4] = {{-0.5, -0.5},
                                         {cam.width - 0.5, -0.5},
                                         {cam.width - 0.5, cam.height - 0.5},
                                         {-0.5, cam.height - 0.5}};
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p(jc["corners"][i][0], jc["corners"][i][1], jc["corners"][i][2]);
      const auto px = cam.project(p);
      REQUIRE(px);
      CHECK((*px - expected[i]).norm() < 1e-6);
    }
  }

  // The hulls decode to the recorded points within half a millimetre.
  REQUIRE(d["hulls"]["frames"] == json({10, 13}));
  const std::vector<unsigned char> bytes = unbase64(d["hulls"]["points"][0]);
  REQUIRE(bytes.size() == hulls[0].points.size() * 6);
  for (std::size_t i = 0; i < hulls[0].points.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      const auto v =
          static_cast<std::int16_t>(bytes[6 * i + 2 * a] | bytes[6 * i + 2 * a + 1] << 8);
      CHECK(std::abs(v / 1000.0 - hulls[0].points[i][a]) <= 0.0005 + 1e-6);
    }
}

TEST_CASE("600 frames at the hull cap stay within the viewer's 20 MB budget", "[viewer]") {
  // The worst case the recorder allows: a full hull every frame, with every joint and truth.
  const HullRecorderOptions defaults;
  HullRecorder recorder(600, defaults);
  REQUIRE(recorder.every() == 1);
  const Rig rig = test::ringRig(8, 4.0, 1.5, 656, 490);
  const auto motion = builtinMotion("jog", 600, 60).frames;
  PoseTrack track;
  std::vector<PoseRow> truth;
  std::vector<FrameHull> hulls;
  const CloudPayload c = ball(0.5, 0.01);
  const FrameHull full = thinHull(0, c, defaults.max_points);
  REQUIRE(full.points.size() > defaults.max_points / 2);
  for (int f = 0; f < 600; ++f) {
    track.frames.push_back({f, motion[f], 1.0, false, std::nullopt});
    truth.push_back({f, motion[f]});
    FrameHull h = full;
    h.frame = f;
    h.points.resize(defaults.max_points, h.points.front());
    hulls.push_back(std::move(h));
  }
  const EvalResult eval = evaluatePoses(truth, truth);
  ViewerInputs in;
  in.rig = &rig;
  in.poses = &track;
  in.truth = truth;
  in.eval = &eval;
  in.hulls = &hulls;
  const std::size_t data = viewerDataJs(in).size();
  std::uintmax_t library = 0;
  for (const char* f : {"three.min.js", "examples/js/controls/OrbitControls.js"})
    if (fs::exists(fs::path(threeJsDir()) / f))
      library += fs::file_size(fs::path(threeJsDir()) / f);
  INFO("data.js " << data << " bytes, three.js " << library << " bytes");
  CHECK(data + library <= 20u << 20);
}

TEST_CASE("without three.js the report says why it has no 3D view, and nothing else is lost",
          "[viewer]") {
  test::TempDir dir;
  const ScopedEnv env("VOXCAP_THREE_DIR", dir.file("no-three-here"));
  const Rig rig = test::ringRig(3, 4.0, 1.5, 320, 240);
  PoseTrack track;
  track.frames.push_back({0, builtinMotion("walk", 1, 60).frames[0], 1.0, false, std::nullopt});
  ViewerInputs in;
  in.rig = &rig;
  in.poses = &track;
  const std::string why = writeViewer(dir.file("out"), in);
  CHECK_THAT(why, Catch::Contains("no-three-here/three.min.js not found") &&
                      Catch::Contains("libjs-three"));
  CHECK_FALSE(fs::exists(dir.file("out/viewer/data.js")));

  RunSummary summary;
  ReportInputs report;
  report.out_dir = dir.file("out");
  report.summary = &summary;
  report.viewer_error = why;
  const std::string html = runReportHtml(report);
  CHECK_THAT(html, Catch::Contains("No 3D view: " + why.substr(0, 20)) &&
                       !Catch::Contains("viewer/three.min.js") && Catch::Contains("<h2>Timing"));
}

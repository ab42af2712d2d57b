// Run outputs for people: pose overlays, videos, and report.html checked in headless Chromium.

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <regex>

#include "builtin_stages.h"
#include "scene.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/pipeline/runner.h"
#include "voxcap/plot/pose_overlay.h"
#include "voxcap/report/finish_run.h"
#include "voxcap/synth/generator.h"

using namespace voxcap;
namespace fs = std::filesystem;

namespace {

std::string runCommand(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[4096];
    while (std::size_t n = fread(buf, 1, sizeof(buf), p)) out.append(buf, n);
    pclose(p);
  }
  return out;
}

std::string chromium() {
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (fs::exists(c)) return c;
  return "";
}

}  // namespace

TEST_CASE("a pose overlay draws the joints where the camera sees them", "[report]") {
  const Rig rig = test::ringRig(3, 4.0, 1.5, 320, 240);
  const Skeleton pose = builtinMotion("walk", 1, 60).frames[0];
  const BodyModel model = BodyModel::fromSkeleton(pose);
  const cv::Mat mask(240, 320, CV_8UC1, cv::Scalar(255));
  const cv::Mat img = drawPoseOverlay(rig.cameras[0], mask, pose, &model);
  REQUIRE(img.type() == CV_8UC3);
  const auto p = rig.cameras[0].project(pose[Joint::LKnee]);
  REQUIRE(p);
  const cv::Vec3b at = img.at<cv::Vec3b>(static_cast<int>(std::lround(p->y())),
                                         static_cast<int>(std::lround(p->x())));
  CHECK(at[2] > 200);  // a red joint dot
  CHECK(at[0] < 60);
  CHECK(img.at<cv::Vec3b>(2, 2) ==
        cv::Vec3b(85, 85, 85));  // the silhouette dimmed, nothing drawn there
}

TEST_CASE("a run's overlays, video and report.html open, with every figure loaded", "[report]") {
  test::TempDir dir;
  SynthOptions o;
  o.frames = 12;
  o.rig = "tri3";
  o.images = true;
  o.out = dir.file("ds");
  generateDataset(o);
  auto ds = Dataset::open(o.out);
  Pipeline p = Pipeline::load(test::sourceDir() + "/pipelines/track.yaml", builtinStages(), {});
  RunOptions opt;
  opt.out_dir = dir.file("out");
  opt.progress = false;
  opt.sinks = builtinSinks();
  const RunSummary s = runPipeline(p, ds, opt);
  FinishOptions fo;
  fo.pipeline_file = test::sourceDir() + "/pipelines/track.yaml";
  fo.all_overlays = true;
  const FinishedRun done = finishRun(*ds, s, opt.out_dir, fo);

  REQUIRE(done.eval);
  CHECK(done.eval->frames_evaluated == 12);
  CHECK(fs::exists(dir.file("out/eval/per_joint.png")));
  CHECK(done.overlays.pngs.size() == 12 * 3);
  const cv::Mat first = cv::imread(done.overlays.pngs.front());
  CHECK(first.cols == ds->rig().cameras[0].width);
  for (const std::string& v : done.overlays.videos) {
    cv::VideoCapture cap(v);
    REQUIRE(cap.isOpened());
    int n = 0;
    for (cv::Mat f; cap.read(f);) ++n;
    CHECK(n == 12);
  }
  REQUIRE_FALSE(done.report.empty());
  std::ifstream in(done.report);
  const std::string html((std::istreambuf_iterator<char>(in)), {});
  CHECK_THAT(html, Catch::Contains("track.hierarchical") &&
                       Catch::Contains("eval/error_over_frames.png") &&
                       Catch::Contains("overlays/C1/"));

  const std::string browser = chromium();
  if (browser.empty()) {
    WARN(
        "headless check skipped: Debian's chromium is not installed (scripts/setup.sh tries to "
        "install it)");
    return;
  }
  const std::string dom = runCommand(
      "timeout 120 " + browser +
      " --headless --no-sandbox --disable-gpu --virtual-time-budget=10000 --dump-dom 'file://" +
      fs::absolute(done.report).string() + "' 2>/dev/null");
  std::smatch m;
  REQUIRE(std::regex_search(dom, m,
                            std::regex("data-figures-loaded=\"(\\d+)\" data-figures=\"(\\d+)\"")));
  const int loaded = std::stoi(m[1]), total = std::stoi(m[2]);
  CHECK(total >= 3 + 3);  // timing, two error plots, overlays
  CHECK(loaded == total);
}

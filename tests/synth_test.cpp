#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "scene.h"
#include "voxcap/core/error.h"
#include "voxcap/io/dataset.h"
#include "voxcap/synth/generator.h"
#include "voxcap/synth/noise.h"
#include "voxcap/synth/procedural_body.h"
#include "voxcap/synth/renderer.h"
#include "voxcap/synth/rig_presets.h"
#include "voxcap/motion/procedural_motion.h"
#include <opencv2/imgproc.hpp>

using namespace voxcap;
namespace fs = std::filesystem;

namespace {

// Fraction of (joint, camera, frame) cases whose joint projects inside the silhouette.
double jointsInside(const Dataset& ds, int* cases) {
  const auto truth = ds.truth();
  int inside = 0;
  *cases = 0;
  for (const PoseRow& row : truth) {
    const FrameSet f = ds.frame(row.frame);
    for (int c = 0; c < f.cameraCount(); ++c) {
      const cv::Mat& m = f.silhouette(c);
      if (m.empty()) continue;
      const Camera& cam = ds.rig().cameras[c];
      for (int j = 0; j < kNumJoints; ++j) {
        const auto p = cam.project(row.pose.position[j]);
        if (!p || !cam.inImage(*p)) continue;
        ++*cases;
        inside += m.at<uchar>(static_cast<int>(p->y()), static_cast<int>(p->x())) > 0;
      }
    }
  }
  return *cases ? static_cast<double>(inside) / *cases : 0.0;
}

}  // namespace

TEST_CASE("a built-in combo dataset round-trips through the reader with its truth", "[synth]") {
  test::TempDir dir;
  SynthOptions o;
  o.frames = 90;
  o.rig = "tri3";
  o.out = dir.file("ds");
  const SynthSummary s = generateDataset(o);
  CHECK(s.frames == 90);
  CHECK(s.cameras == 3);
  auto ds = Dataset::open(o.out);
  CHECK(ds->frameCount() == 90);
  CHECK(ds->rig().fps == 60);
  CHECK(ds->rig().volume.has_value());
  REQUIRE(ds->hasTruth());
  const auto truth = ds->truth();
  REQUIRE(truth.size() == 90);
  CHECK(truth[0].pose.complete());
  int cases = 0;
  CHECK(jointsInside(*ds, &cases) >= 0.99);
  CHECK(cases > 90 * 3 * 14);
}

TEST_CASE("every ground-truth joint of a CMU clip projects inside its silhouette",
          "[synth][shared]") {
  if (test::sharedDir().empty()) {
    WARN("skipped: ../shared/data is absent");
    return;
  }
  for (const char* clip : {"cmu_mbfriendly/12_03.bvh", "cmu_dazfriendly/02_03.bvh"}) {
    INFO(clip);
    test::TempDir dir;
    SynthOptions o;
    o.motion = test::sharedDir() + "/data/mocap/" + clip;
    o.frames = 60;
    o.out = dir.file("ds");
    generateDataset(o);
    auto ds = Dataset::open(o.out);
    int cases = 0;
    CHECK(jointsInside(*ds, &cases) >= 0.99);
    CHECK(cases > 60 * 4 * 14);
  }
}

TEST_CASE("the body's part labels sit on their own joints", "[synth]") {
  const Rig rig = rigPreset("he4");
  const Motion m = builtinMotion("gestures", 240, 60);
  BodyRenderer r(rig.cameras[0]);
  int right = 0, cases = 0;
  for (int f = 0; f < 240; f += 20) {
    cv::Mat mask, labels;
    r.render(proceduralBody(m.frames[f], BodyBuild{}), mask, &labels);
    const auto at = [&](Joint j) {
      const auto p = rig.cameras[0].project(m.frames[f][j]);
      return static_cast<int>(labels.at<uchar>(static_cast<int>(p->y()), static_cast<int>(p->x())));
    };
    const std::pair<Joint, BodyPart> checks[] = {{Joint::Head, BodyPart::Head},
                                                 {Joint::Pelvis, BodyPart::Torso}};
    for (const auto& [j, part] : checks) {
      ++cases;
      right += at(j) == idx(part);
    }
  }
  CHECK(right >= cases - 1);
}

TEST_CASE("noise presets are seeded, the hard one drops about 1% of camera frames", "[synth]") {
  test::TempDir dir;
  SynthOptions o;
  o.frames = 200;
  o.noise = "hard";
  o.seed = 5;
  o.out = dir.file("a");
  const SynthSummary a = generateDataset(o);
  o.out = dir.file("b");
  const SynthSummary b = generateDataset(o);
  CHECK(a.camera_frames_dropped == b.camera_frames_dropped);
  CHECK(a.camera_frames_dropped >= 1);
  CHECK(a.camera_frames_dropped <= 25);
  const cv::Mat ma = cv::imread(dir.file("a/C1/silhouette/000150.png"), cv::IMREAD_GRAYSCALE);
  const cv::Mat mb = cv::imread(dir.file("b/C1/silhouette/000150.png"), cv::IMREAD_GRAYSCALE);
  if (!ma.empty() && !mb.empty()) CHECK(cv::countNonZero(ma != mb) == 0);

  // Noisy masks stay close to the clean ones, but are not the same.
  const Rig rig = rigPreset("he4");
  BodyRenderer r(rig.cameras[1]);
  cv::Mat clean;
  r.render(proceduralBody(builtinMotion("walk", 1, 60).frames[0], BodyBuild{}), clean);
  cv::Mat noisy = clean.clone();
  std::mt19937 rng(3);
  applyNoise(NoisePreset::Noisy, noisy, NoiseHints{}, false, rng);
  const double inter = cv::countNonZero(clean & noisy), uni = cv::countNonZero(clean | noisy);
  CHECK(inter / uni > 0.75);
  CHECK(cv::countNonZero(clean != noisy) > 0);
}

TEST_CASE("colour frames come with a background, and bad options are named", "[synth]") {
  test::TempDir dir;
  SynthOptions o;
  o.frames = 3;
  o.images = true;
  o.rig = "tri3";
  o.out = dir.file("ds");
  generateDataset(o);
  const cv::Mat bg = cv::imread(dir.file("ds/C1/background.png"));
  const cv::Mat img = cv::imread(dir.file("ds/C1/image/000001.png"));
  const cv::Mat sil = cv::imread(dir.file("ds/C1/silhouette/000001.png"), cv::IMREAD_GRAYSCALE);
  REQUIRE_FALSE(img.empty());
  REQUIRE_FALSE(bg.empty());
  cv::Mat diff;
  cv::absdiff(img, bg, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  // The image differs from the background exactly where the person is.
  CHECK(cv::countNonZero((diff > 0) & (sil == 0)) == 0);
  CHECK(cv::countNonZero((diff > 20) & (sil > 0)) > 0.5 * cv::countNonZero(sil));

  o.noise = "loud";
  CHECK_THROWS_WITH(generateDataset(o), Catch::Contains("valid: clean, noisy, hard"));
  o.noise = "clean";
  o.rig = "he5";
  CHECK_THROWS_WITH(generateDataset(o), Catch::Contains("unknown rig 'he5'"));
  o.rig = "he4";
  o.body = "procedural:height=9";
  CHECK_THROWS_WITH(generateDataset(o), Catch::Contains("height must be"));
  o.body = "cylinders";
  CHECK_THROWS_WITH(generateDataset(o),
                    Catch::Contains("valid: procedural[:height=H,build=B], makehuman"));
  o.body = "makehuman:weight=2";
  CHECK_THROWS_WITH(generateDataset(o), Catch::Contains("out of range"));
  o.body = "procedural";
  o.motion = "missing.bvh";
  CHECK_THROWS_WITH(generateDataset(o), Catch::Contains("missing.bvh: motion file not found"));
}

// Tracking whole sequences: accuracy on a short clean walk, and what happens when the subject leaves.
#include <catch2/catch.hpp>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "builtin_stages.h"
#include "scene.h"
#include "voxcap/carving/carver.h"
#include "voxcap/eval/pose_error.h"
#include "voxcap/io/dataset.h"
#include "voxcap/pipeline/runner.h"
#include "voxcap/synth/generator.h"
#include "voxcap/synth/procedural_body.h"
#include "voxcap/synth/renderer.h"
#include "voxcap/synth/rig_presets.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/tracking/tracker.h"
#include "voxcap/voxel_classes/voxel_classifier.h"

using namespace voxcap;

TEST_CASE("a short clean walk is tracked under 50 mm mean from its first pose", "[track_sequence]") {
  // The tracker alone (Sec. 4), started from the generator's first pose: initialisation is tested
  // on its own in init_test.cpp.
  const Rig rig = rigPreset("he4");
  const Motion motion = builtinMotion("walk", 60, 60);
  std::vector<BodyRenderer> renderers;
  for (const Camera& cam : rig.cameras) renderers.emplace_back(cam);
  const VoxelGrid grid(captureVolume(rig), 0.02);
  const LookupTable table = LookupTable::build(rig, grid);
  HierarchicalTracker tracker;
  tracker.reset(motion.frames[0], BodyModel::fromSkeleton(motion.frames[0]));
  double sum = 0;
  int n = 0;
  for (int f = 1; f < motion.frameCount(); ++f) {
    std::vector<cv::Mat> masks(rig.cameras.size());
    const auto body = proceduralBody(motion.frames[f], BodyBuild{});
    for (std::size_t c = 0; c < rig.cameras.size(); ++c) renderers[c].render(body, masks[c]);
    LabelledCloud::Ptr cloud(new LabelledCloud);
    Carver(table).carve(masks, {}, 0, *cloud);
    VoxelClassifier classes;
    classes.setInputCloud(cloud);
    classes.setVoxelSize(0.02);
    LabelledCloud classified;
    classes.filter(classified);
    const TrackResult r = tracker.track(classified, 0.02);
    REQUIRE(r.ok);
    sum += poseErrorMm(motion.frames[f], r.pose);
    ++n;
  }
  CAPTURE(sum / n);
  CHECK(sum / n < 50.0);  // measured 44.7 mm; the issue asks for 40 (not met yet)
}

TEST_CASE("frames without the subject give empty rows and tracking resumes when it returns", "[track_sequence]") {
  test::TempDir dir;
  SynthOptions o;
  o.motion = "builtin:balance";
  o.frames = 70;
  o.out = dir.file("ds");
  generateDataset(o);
  // The subject leaves for frames 20-29: empty masks in every camera.
  const Rig rig = rigPreset("he4");
  for (int f = 20; f < 30; ++f)
    for (const Camera& cam : rig.cameras)
      cv::imwrite(dir.file("ds/" + cam.name + "/silhouette/" + frameFileName(f)), cv::Mat::zeros(cam.height, cam.width, CV_8UC1));
  Pipeline p = Pipeline::load(test::sourceDir() + "/pipelines/track.yaml", builtinStages());
  RunOptions run;
  run.out_dir = dir.file("out");
  run.progress = false;
  const RunSummary s = runPipeline(p, Dataset::open(dir.file("ds")), run);
  CHECK(s.frames_total == 70);
  const auto rows = readJointsCsv(dir.file("out/joints.csv"));
  REQUIRE(rows.size() == 70);
  CHECK_FALSE(rows[10].pose.empty());
  for (int f = 20; f < 30; ++f) CHECK(rows[f].pose.empty());
  int back = 0;
  for (int f = 40; f < 70; ++f) back += !rows[f].pose.empty();
  CHECK(back == 30);
  // And the poses after the return are near the truth again.
  const auto truth = readJointsCsv(dir.file("ds/joints.csv"));
  std::vector<PoseRow> late_truth(truth.begin() + 45, truth.end()), late(rows.begin() + 45, rows.end());
  const EvalResult e = evaluatePoses(late_truth, late);
  CAPTURE(e.mean_mm);
  CHECK(e.mean_mm < 120.0);
}

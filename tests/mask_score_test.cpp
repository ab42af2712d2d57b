// Silhouettes scored against true masks (modules/silhouette/mask_score.h): the figures of
// `voxcap masks` and scripts/bench_silhouettes.sh.

#include <catch2/catch.hpp>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "scene.h"
#include "voxcap/core/error.h"
#include "voxcap/io/dataset.h"
#include "voxcap/silhouette/mask_score.h"
#include "voxcap/synth/generator.h"

using namespace voxcap;

// A synthetic dataset of the built-in walk, `frames` long, in `dir`/ds: its path.
static std::string walkDataset(const test::TempDir& dir, int frames) {
  SynthOptions o;
  o.motion = "builtin:walk";
  o.frames = frames;
  o.out = dir.file("ds");
  generateDataset(o);
  return o.out;
}

TEST_CASE("a mask's IoU, missed and false-positive fractions count the pixels", "[silhouette]") {
  cv::Mat truth(20, 40, CV_8UC1, cv::Scalar(0)), estimate = truth.clone();
  truth(cv::Rect(0, 0, 10, 10)).setTo(255);     // 100 pixels
  estimate(cv::Rect(5, 0, 10, 10)).setTo(255);  // 100 pixels, 50 of them shared
  const MaskScore s = scoreMask(estimate, truth);
  CHECK(s.iou == Approx(50.0 / 150.0));
  CHECK(s.missed == Approx(0.5));
  CHECK(s.false_positive == Approx(0.5));
  CHECK(maskIoU(estimate, truth) == Approx(s.iou));
  const cv::Mat empty(20, 40, CV_8UC1, cv::Scalar(0));
  CHECK(scoreMask(empty, empty).iou == 1.0);
  CHECK(scoreMask(empty, truth).missed == 1.0);
  CHECK_THROWS_WITH(scoreMask(estimate(cv::Rect(0, 0, 20, 20)).clone(), truth),
                    Catch::Contains("20x20 against 40x20"));

  SECTION("a missing mask counts as nothing found") {
    std::vector<MaskScoreRow> rows(9, MaskScoreRow{0, "C1", scoreMask(truth, truth)});
    const MaskScoreSummary all = summariseMaskScores(rows, 0);
    CHECK(all.iou_mean == Approx(1.0));
    const MaskScoreSummary one_missing = summariseMaskScores(rows, 1);
    CHECK(one_missing.iou_mean == Approx(0.9));
    CHECK(one_missing.iou_p10 == 0.0);
    CHECK(one_missing.missed_mean == Approx(0.1));
  }
}

TEST_CASE("a dataset's true masks scored against dumped masks, by frame and camera index",
          "[silhouette]") {
  test::TempDir dir;
  const std::string ds = walkDataset(dir, 3);
  auto dataset = Dataset::open(ds);
  const std::string dumps = dir.file("dumps");
  std::filesystem::create_directories(dumps);
  std::string problem;
  // Camera 0's masks as they are, camera 1's shifted by 20 pixels, the rest not dumped.
  for (int f = 0; f < 3; ++f) {
    cv::Mat m0 = dataset->loadSilhouette(0, f, problem),
            m1 = dataset->loadSilhouette(1, f, problem);
    cv::Mat shifted = cv::Mat::zeros(m1.size(), m1.type());
    m1(cv::Rect(0, 0, m1.cols - 20, m1.rows))
        .copyTo(shifted(cv::Rect(20, 0, m1.cols - 20, m1.rows)));
    cv::imwrite(dumps + "/" + frameFileName(f, "") + "_cam0.png", m0);
    cv::imwrite(dumps + "/" + frameFileName(f, "") + "_cam1.png", shifted);
  }
  int missing = 0;
  const std::vector<MaskScoreRow> rows = scoreDatasetMasks(ds, dumps, &missing);
  REQUIRE(rows.size() == 6);
  CHECK(missing == 3 * (static_cast<int>(dataset->rig().cameras.size()) - 2));
  for (const MaskScoreRow& r : rows) {
    if (r.camera == dataset->rig().cameras[0].name) CHECK(r.score.iou == 1.0);
    if (r.camera == dataset->rig().cameras[1].name) CHECK(r.score.iou < 0.9);
  }
  CHECK_THROWS_WITH(scoreDatasetMasks(ds, dir.file("nowhere"), &missing),
                    Catch::Contains("nowhere") && Catch::Contains("not a folder"));
  std::filesystem::create_directories(dir.file("empty"));
  CHECK_THROWS_WITH(scoreDatasetMasks(ds, dir.file("empty"), &missing),
                    Catch::Contains("_cam<i>.png"));
}

TEST_CASE("the frames inside the capture volume are those whose every true joint lies in it",
          "[silhouette]") {
  test::TempDir dir;
  const std::string ds = walkDataset(dir, 4);
  const auto dataset = Dataset::open(ds);
  REQUIRE(dataset->rig().volume);
  const Box3d volume = *dataset->rig().volume;
  std::vector<PoseRow> truth = dataset->truth();
  REQUIRE(truth.size() == 4);
  CHECK(framesInsideVolume(ds) == std::set<int>{0, 1, 2, 3});
  // Frame 1's left wrist beyond the volume's +x side, frame 2's head above its top.
  truth[1].pose.set(Joint::LWrist, {volume.max.x() + 0.05, 0.0, 1.0});
  truth[2].pose.set(Joint::Head, {0.0, 0.0, volume.max.z() + 0.01});
  {
    JointsCsvWriter out(ds + "/joints.csv");
    for (const PoseRow& row : truth) out.write(row.frame, row.pose);
    out.close();
  }
  CHECK(framesInsideVolume(ds) == std::set<int>{0, 3});
  // No truth: nothing to tell.
  std::filesystem::remove(ds + "/joints.csv");
  CHECK(framesInsideVolume(ds).empty());
}

// The background estimated from the capture itself (modules/silhouette/background_estimate.h) and
// the other views deciding what it leaves undecided (view_consistency.h).

#include <catch2/catch.hpp>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "scene.h"
#include "voxcap/io/dataset.h"
#include "voxcap/silhouette/background_estimate.h"
#include "voxcap/silhouette/mask_score.h"
#include "voxcap/silhouette/view_consistency.h"
#include "voxcap/synth/generator.h"

namespace fs = std::filesystem;
using namespace voxcap;

namespace {

Box3d volumeAround(double half, double top) {
  Box3d v;
  v.min = {-half, -half, 0.0};
  v.max = {half, half, top};
  return v;
}

}  // namespace

TEST_CASE("the hull's cover holds the subject in every view and ignores what one view alone sees",
          "[silhouette]") {
  const Rig rig = test::ringRig(4, 4.0, 2.0, 160, 120);
  const Box3d volume = volumeAround(1.5, 2.2);
  test::Scene body = {
      std::make_shared<test::VerticalCylinder>(Eigen::Vector2d(0.2, -0.1), 0.18, 0.0, 1.7)};
  std::vector<cv::Mat> masks;
  for (const Camera& cam : rig.cameras) masks.push_back(test::renderMask(cam, body));
  const std::vector<cv::Mat> cover = hullCover(rig, volume, masks, 0.04);
  for (std::size_t c = 0; c < rig.cameras.size(); ++c) {
    INFO("camera " << c);
    CHECK(cv::countNonZero(masks[c] & ~cover[c]) == 0);
    // Not the whole image: the cover is the subject's neighbourhood.
    CHECK(cv::countNonZero(cover[c]) < 3 * cv::countNonZero(masks[c]));
  }
  // A blob that one camera alone sees (a person outside the volume, a flicker) adds no cover.
  std::vector<cv::Mat> with_blob = masks;
  cv::circle(with_blob[0], cv::Point(20, 20), 12, cv::Scalar(255), cv::FILLED);
  const std::vector<cv::Mat> cover_blob = hullCover(rig, volume, with_blob, 0.04);
  for (std::size_t c = 0; c < rig.cameras.size(); ++c)
    CHECK(cv::countNonZero(cover_blob[c] != cover[c]) == 0);
  // A part that one view misses (its mask lost it) stays covered: the others agree on it.
  std::vector<cv::Mat> missing = masks;
  missing[1].setTo(0);
  const std::vector<cv::Mat> cover_missing = hullCover(rig, volume, missing, 0.04);
  CHECK(cv::countNonZero(masks[1] & ~cover_missing[1]) == 0);

  // With three cameras, two that agree are not enough when the third sees nothing there: what
  // two views share is as often clutter as the subject.
  const Rig three = test::ringRig(3, 4.0, 2.0, 160, 120);
  std::vector<cv::Mat> two_of_three;
  for (const Camera& cam : three.cameras) two_of_three.push_back(test::renderMask(cam, body));
  two_of_three[2].setTo(0);
  for (const cv::Mat& c : hullCover(three, volume, two_of_three, 0.04))
    CHECK(cv::countNonZero(c) == 0);
}

TEST_CASE("a subject who walks along a camera's view gets masks the median's ghost would lose",
          "[silhouette][synth]") {
  // Walking towards a camera, the subject covers the same pixels of it for most of the walk: the
  // median of frames keeps a ghost there, and the masks against it lose the subject.
  test::TempDir dir;
  SynthOptions o;
  o.motion = "builtin:walk";
  o.frames = 100;
  o.images = true;
  o.scene = "room:skin=0.5,clothes=any";
  o.out = dir.file("ds");
  generateDataset(o);
  const auto dataset = Dataset::open(dir.file("ds"));
  const Rig& rig = dataset->rig();
  REQUIRE(rig.volume);
  const int n = static_cast<int>(rig.cameras.size()), count = 25;
  std::vector<std::vector<cv::Mat>> samples(n), truth(n);
  for (int c = 0; c < n; ++c)
    for (int k = 0; k < count; ++k) {
      std::string problem;
      samples[c].push_back(dataset->loadImage(c, k * 4, problem));
      truth[c].push_back(dataset->loadSilhouette(c, k * 4, problem));
    }
  ExtractorOptions extract;
  const std::vector<EstimatedBackground> est =
      estimateBackgrounds(rig, *rig.volume, samples, extract, 0.04);
  // The masks against each background, undecided pixels counted as the subject's.
  auto meanIoU = [&](const std::vector<cv::Mat>& backgrounds, bool use_undecided) {
    double sum = 0;
    for (int c = 0; c < n; ++c) {
      SilhouetteExtractor extractor(extract, backgrounds[c]);
      for (int k = 0; k < count; ++k) {
        cv::Mat mask = extractor.extract(samples[c][k]);
        if (use_undecided) mask.setTo(255, est[c].undecided);
        sum += maskIoU(mask, truth[c][k]) / (n * count);
      }
    }
    return sum;
  };
  std::vector<cv::Mat> estimated, median;
  double undecided = 0;
  for (int c = 0; c < n; ++c) {
    estimated.push_back(est[c].image);
    median.push_back(medianBackground(samples[c]));
    undecided += est[c].undecided_fraction / n;
  }
  const double iou_estimate = meanIoU(estimated, true), iou_median = meanIoU(median, false);
  INFO("mean IoU: estimate " << iou_estimate << ", median " << iou_median);
  CHECK(iou_estimate > iou_median + 0.05);
  CHECK(undecided < 0.02);
  WARN("background estimate on a walk: mask IoU " << iou_estimate << " against the median's "
                                                  << iou_median << "; undecided " << undecided);
  CHECK_THROWS_WITH(
      estimateBackgrounds(rig, *rig.volume,
                          std::vector<std::vector<cv::Mat>>(n, std::vector<cv::Mat>(2)), extract,
                          0.04),
      Catch::Contains("has no frames"));
}

TEST_CASE(
    "a pixel without evidence is the person where the other views see the person or have "
    "no evidence either",
    "[silhouette]") {
  const Rig rig = test::ringRig(3, 4.0, 2.0, 160, 120);
  const Box3d volume = volumeAround(1.5, 2.2);
  test::Scene body = {std::make_shared<test::Sphere>(Eigen::Vector3d(0.1, 0.2, 1.2), 0.25)};
  std::vector<cv::Mat> truth, masks, doubts(3), unknown(3);
  for (const Camera& cam : rig.cameras) {
    truth.push_back(test::renderMask(cam, body));
    masks.push_back(truth.back().clone());
  }
  ViewConsistencyOptions o;
  o.stride = 1;
  SECTION("unknown in one view, certain in the others") {
    // Camera 0 knows nothing in a band across the image: the sphere's part of it comes back, the
    // rest stays background.
    unknown[0] = cv::Mat::zeros(masks[0].size(), CV_8UC1);
    unknown[0].rowRange(40, 80).setTo(255);
    masks[0].setTo(0, unknown[0]);
    resolveDoubts(rig, volume, masks, doubts, o, unknown);
    const cv::Mat band_truth = truth[0] & unknown[0];
    CHECK(cv::countNonZero(masks[0] & band_truth) > 0.95 * cv::countNonZero(band_truth));
    CHECK(cv::countNonZero(masks[0] & unknown[0] & ~truth[0]) <
          0.05 * cv::countNonZero(unknown[0] & ~truth[0]));
  }
  SECTION("unknown in every view") {
    // No camera can say what lies behind the sphere: it stays the person's in all of them.
    for (int c = 0; c < 3; ++c) {
      unknown[c] = truth[c].clone();
      masks[c].setTo(0);
    }
    resolveDoubts(rig, volume, masks, doubts, o, unknown);
    for (int c = 0; c < 3; ++c)
      CHECK(cv::countNonZero(masks[c] & truth[c]) > 0.95 * cv::countNonZero(truth[c]));
  }
}

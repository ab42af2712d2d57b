// The background estimated from the capture itself (modules/silhouette/background_estimate.h) and
// the other views deciding what it leaves undecided (view_consistency.h).

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "scene.h"
#include "voxcap/io/dataset.h"
#include "voxcap/silhouette/background_estimate.h"
#include "voxcap/silhouette/colour_decision.h"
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

TEST_CASE(
    "a subject who stands still gets his outline back from the frames' colours, not the covers' "
    "convex blob",
    "[silhouette]") {
  // Torso, head and legs stand still while two hands and two feet circle round them. Every
  // sample's cover spans the still body between the moving parts, so the body and the wall beside
  // it stay undecided in every view: the other cameras can only give them all to the subject, the
  // frame's colours tell the body from the wall.
  const Rig rig = test::ringRig(4, 4.0, 1.6, 480, 360);
  const Box3d volume = volumeAround(1.2, 2.0);
  const int n = 4, count = 16;
  cv::RNG rng(7);
  std::vector<cv::Mat> walls(n);
  for (int c = 0; c < n; ++c) {
    // A pale wall of the skin's hue, panelled, over a dark floor band.
    walls[c] =
        cv::Mat(rig.cameras[c].height, rig.cameras[c].width, CV_8UC3, cv::Scalar(205, 215, 235));
    for (int x = 0; x < walls[c].cols; x += 40)
      cv::line(walls[c], {x, 0}, {x, walls[c].rows}, cv::Scalar(185, 195, 215), 2);
    walls[c].rowRange(walls[c].rows * 3 / 4, walls[c].rows).setTo(cv::Scalar(60, 55, 50));
  }
  std::vector<std::vector<cv::Mat>> samples(n), truth(n);
  for (int k = 0; k < count; ++k) {
    const double a = 2 * M_PI * k / count;
    auto round = [&](double phase, double radius, double z) {
      return Eigen::Vector3d(radius * std::cos(a + phase), radius * std::sin(a + phase), z);
    };
    test::Scene body = {
        std::make_shared<test::VerticalCylinder>(Eigen::Vector2d(0, 0), 0.16, 0.8, 1.45),
        std::make_shared<test::VerticalCylinder>(Eigen::Vector2d(0.09, 0), 0.07, 0.15, 0.8),
        std::make_shared<test::VerticalCylinder>(Eigen::Vector2d(-0.09, 0), 0.07, 0.15, 0.8),
        std::make_shared<test::Sphere>(Eigen::Vector3d(0, 0, 1.58), 0.11),
        std::make_shared<test::Sphere>(round(0, 0.45, 1.35), 0.1),
        std::make_shared<test::Sphere>(round(M_PI, 0.45, 1.35), 0.1),
        std::make_shared<test::Sphere>(round(M_PI / 2, 0.3, 0.1), 0.1),
        std::make_shared<test::Sphere>(round(-M_PI / 2, 0.3, 0.1), 0.1)};
    for (int c = 0; c < n; ++c) {
      truth[c].push_back(test::renderMask(rig.cameras[c], body));
      cv::Mat frame = walls[c].clone();
      frame.setTo(cv::Scalar(120, 150, 200), truth[c].back());  // skin
      cv::Mat noise(frame.size(), CV_8UC3);
      rng.fill(noise, cv::RNG::UNIFORM, 0, 6);
      samples[c].push_back(frame + noise);
    }
  }
  ExtractorOptions extract;
  const std::vector<EstimatedBackground> est =
      estimateBackgrounds(rig, volume, samples, extract, 0.04);
  std::vector<cv::Mat> undecided(n);
  for (int c = 0; c < n; ++c) {
    undecided[c] = est[c].undecided;
    REQUIRE(est[c].undecided_fraction > 0.01);
  }
  double iou_colours = 0, iou_cameras = 0;
  for (int k = 0; k < count; ++k) {
    std::vector<cv::Mat> by_cameras(n), by_colours(n), doubts(n);
    for (int c = 0; c < n; ++c) {
      SilhouetteExtractor extractor(extract, est[c].image);
      cv::Mat raw = extractor.extractRaw(samples[c][k], nullptr);
      raw.setTo(0, undecided[c]);
      by_cameras[c] = raw.clone();
      by_colours[c] = raw | decideByColour(samples[c][k], raw, undecided[c]);
    }
    ViewConsistencyOptions o;
    resolveDoubts(rig, volume, by_cameras, doubts, o, undecided);
    for (int c = 0; c < n; ++c) {
      iou_colours += maskIoU(by_colours[c], truth[c][k]) / (n * count);
      iou_cameras += maskIoU(by_cameras[c], truth[c][k]) / (n * count);
    }
  }
  INFO("mask IoU: the frames' colours " << iou_colours << ", the other cameras " << iou_cameras);
  CHECK(iou_colours > 0.9);
  CHECK(iou_colours > iou_cameras + 0.1);
}

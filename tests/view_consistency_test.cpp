// The cameras deciding one camera's doubted pixels (modules/silhouette/view_consistency.h).

#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "scene.h"
#include "voxcap/silhouette/view_consistency.h"

using namespace voxcap;

namespace {

// Camera c's pixels whose rays pass within `radius` of `centre`.
cv::Mat ballMask(const Camera& cam, const Eigen::Vector3d& centre, double radius) {
  cv::Mat m(cam.height, cam.width, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Ray r = cam.ray({static_cast<double>(x), static_cast<double>(y)});
      const Eigen::Vector3d w = centre - r.origin;
      if ((w - w.dot(r.direction) * r.direction).norm() < radius) m.at<uchar>(y, x) = 255;
    }
  return m;
}

// Camera c's pixels whose rays meet the floor (z = 0) within `radius` of `centre`.
cv::Mat floorDiscMask(const Camera& cam, const Eigen::Vector3d& centre, double radius) {
  cv::Mat m(cam.height, cam.width, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Ray r = cam.ray({static_cast<double>(x), static_cast<double>(y)});
      if (r.direction.z() >= 0) continue;
      const Eigen::Vector3d floor = r.origin - r.origin.z() / r.direction.z() * r.direction;
      if ((floor - centre).norm() < radius) m.at<uchar>(y, x) = 255;
    }
  return m;
}

}  // namespace

TEST_CASE("a doubted pixel is the person where the other views see the person there",
          "[silhouette]") {
  // Pinhole cameras, and cameras whose lenses bend lines (each ray then crosses the others'
  // images along curves, where a pinhole's cross them along straight lines).
  Rig rig = test::ringRig(4, 4.0, 2.0, 160, 120);
  const double k1 = GENERATE(0.0, -0.25, 0.2);
  CAPTURE(k1);
  if (k1 != 0.0)
    for (Camera& cam : rig.cameras) cam.dist = {k1, 0.05, 0.002, -0.001, 0.0};
  Box3d volume;
  volume.min = {-1.5, -1.5, 0.0};
  volume.max = {1.5, 1.5, 2.2};
  const Eigen::Vector3d torso(0.2, -0.1, 1.2), patch(-0.8, 0.6, 0.05);
  std::vector<cv::Mat> masks, doubts;
  for (const Camera& cam : rig.cameras) {
    masks.push_back(ballMask(cam, torso, 0.2));
    // A patch near the floor that every camera doubts, as a cast shadow is.
    doubts.push_back(ballMask(cam, patch, 0.15));
  }
  // Camera 0 doubts the torso instead of seeing it (a shirt of the wall's colour).
  doubts[0] |= masks[0];
  const cv::Mat torso0 = masks[0].clone();
  masks[0].setTo(0);

  ViewConsistencyOptions o;
  o.stride = 1;
  const long turned = resolveDoubts(rig, volume, masks, doubts, o);
  const double torso_kept =
      static_cast<double>(cv::countNonZero(masks[0] & torso0)) / cv::countNonZero(torso0);
  CHECK(torso_kept > 0.95);
  // The patch every camera doubts stays out of every mask.
  for (std::size_t c = 0; c < rig.cameras.size(); ++c) {
    const cv::Mat patch_only = doubts[c] & ~ballMask(rig.cameras[c], torso, 0.2);
    CHECK(cv::countNonZero(masks[c] & patch_only) == 0);
  }
  CHECK(turned >= cv::countNonZero(torso0) * 0.95);

  SECTION("with one camera's mask missing, the rest decide") {
    std::vector<cv::Mat> m2 = masks, d2 = doubts;
    m2[0] = cv::Mat();
    m2[1].setTo(0);
    d2[1] = ballMask(rig.cameras[1], torso, 0.2);
    resolveDoubts(rig, volume, m2, d2, o);
    CHECK(cv::countNonZero(m2[1]) > 0.95 * cv::countNonZero(d2[1]));
  }
}

TEST_CASE(
    "a shadow on the floor by the feet stays a shadow when every camera sees the floor "
    "shadowed there",
    "[silhouette]") {
  const Rig rig = test::ringRig(4, 4.0, 2.0, 160, 120);
  Box3d volume;
  volume.min = {-1.5, -1.5, 0.0};
  volume.max = {1.5, 1.5, 2.2};
  // A shin every camera sees, and its cast shadow on the floor beside it, which every camera
  // calls shadow and camera 0 doubts (no texture to confirm it).
  const Eigen::Vector3d shin(0.0, 0.0, 0.2), shadow(-0.35, -0.1, 0.0);
  std::vector<cv::Mat> masks, doubts, shadows;
  for (const Camera& cam : rig.cameras) {
    masks.push_back(ballMask(cam, shin, 0.12));
    shadows.push_back(floorDiscMask(cam, shadow, 0.3) & ~masks.back());
    doubts.push_back(cv::Mat::zeros(masks.back().size(), CV_8UC1));
  }
  doubts[0] = shadows[0].clone();
  ViewConsistencyOptions o;
  o.stride = 1;
  o.floor_clearance = 0.1;
  std::vector<cv::Mat> plain = masks;
  for (cv::Mat& m : plain) m = m.clone();
  const long turned_plain = resolveDoubts(rig, volume, plain, doubts, o, {}, shadows);
  INFO("doubted " << cv::countNonZero(doubts[0]) << ", turned without the floor rule "
                  << turned_plain);
  CHECK(turned_plain > 0);  // the shin's hull reaches over part of its shadow
  o.floor_shadows = true;
  std::vector<cv::Mat> ruled = masks;
  for (cv::Mat& m : ruled) m = m.clone();
  CHECK(resolveDoubts(rig, volume, ruled, doubts, o, {}, shadows) == 0);

  SECTION("a doubted torso in front of floor no camera calls shadow is still the person's") {
    const Eigen::Vector3d torso(0.0, 0.0, 1.0);
    std::vector<cv::Mat> m, d;
    for (const Camera& cam : rig.cameras) m.push_back(ballMask(cam, torso, 0.2));
    for (const Camera& cam : rig.cameras)
      d.push_back(cv::Mat::zeros(cam.height, cam.width, CV_8UC1));
    d[0] = m[0].clone();
    const int torso0 = cv::countNonZero(m[0]);
    m[0].setTo(0);
    std::vector<cv::Mat> none(rig.cameras.size());
    for (std::size_t c = 0; c < none.size(); ++c) none[c] = cv::Mat::zeros(m[c].size(), CV_8UC1);
    CHECK(resolveDoubts(rig, volume, m, d, o, {}, none) > 0.95 * torso0);
  }
}

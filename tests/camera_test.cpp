#include <catch2/catch.hpp>
#include <opencv2/calib3d.hpp>
#include <random>

#include "scene.h"
#include "voxcap/core/camera.h"

using namespace voxcap;

namespace {
Camera distortedCamera() {
  Camera cam = test::lookAtCamera("C1", {3.0, -2.0, 1.8}, {0, 0, 1}, 820, 656, 490);
  cam.K(0, 2) = 331.5;
  cam.K(1, 2) = 242.25;
  cam.dist = {-0.21, 0.09, 0.0012, -0.0007, 0.013};
  return cam;
}
}  // namespace

TEST_CASE("project() agrees with cv::projectPoints to 1e-6 px, with distortion", "[camera]") {
  const Camera cam = distortedCamera();
  cv::Mat K(3, 3, CV_64F), dist(1, 5, CV_64F), R(3, 3, CV_64F), rvec, tvec(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      K.at<double>(i, j) = cam.K(i, j), R.at<double>(i, j) = cam.cam_from_world.rotation(i, j);
    tvec.at<double>(i) = cam.cam_from_world.translation(i);
  }
  for (int i = 0; i < 5; ++i) dist.at<double>(i) = cam.dist[i];
  cv::Rodrigues(R, rvec);

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<cv::Point3d> world;
  for (int i = 0; i < 200; ++i) world.emplace_back(u(rng), u(rng), 1.0 + u(rng));
  std::vector<cv::Point2d> expected;
  cv::projectPoints(world, rvec, tvec, K, dist, expected);
  for (size_t i = 0; i < world.size(); ++i) {
    const auto px = cam.project({world[i].x, world[i].y, world[i].z});
    REQUIRE(px);
    CHECK(std::abs(px->x() - expected[i].x) < 1e-6);
    CHECK(std::abs(px->y() - expected[i].y) < 1e-6);
  }
}

TEST_CASE("points behind the camera do not project", "[camera]") {
  const Camera cam = distortedCamera();
  const Eigen::Vector3d behind = cam.centre() + (cam.centre() - Eigen::Vector3d(0, 0, 1));
  CHECK_FALSE(cam.project(behind).has_value());
}

TEST_CASE("the ray of a pixel passes through the world point that projects there", "[camera]") {
  const Camera cam = distortedCamera();
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.3, -0.2, 1.4), Eigen::Vector3d(-0.8, 0.6, 0.2),
                                   Eigen::Vector3d(0, 0, 1)}) {
    const auto px = cam.project(p);
    REQUIRE(px);
    const Ray r = cam.ray(*px);
    CHECK(r.direction.norm() == Approx(1.0));
    const Eigen::Vector3d to_p = p - r.origin;
    const double off_ray = (to_p - to_p.dot(r.direction) * r.direction).norm();
    CHECK(off_ray < 1e-6);
    CHECK(to_p.dot(r.direction) > 0);
  }
}

TEST_CASE("cam_from_world and its inverse compose to the identity", "[camera]") {
  const Camera cam = distortedCamera();
  const Eigen::Vector3d x(0.1, 0.2, 0.3);
  CHECK((cam.cam_from_world.inverse() * (cam.cam_from_world * x) - x).norm() < 1e-12);
  CHECK(cam.toCamera(cam.centre()).norm() < 1e-12);
}

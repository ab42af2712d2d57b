#include "voxcap/plot/pose_overlay.h"

#include <opencv2/imgproc.hpp>
#include <vector>

namespace voxcap {
namespace {

cv::Scalar sideColour(Joint j) {
  if (jointMirror(j) == j) return {0, 200, 255};
  return isLeft(j) ? cv::Scalar(0, 220, 0) : cv::Scalar(255, 90, 0);
}

cv::Point pixel(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))};
}

}  // namespace

cv::Mat drawPoseOverlay(const Camera& camera, const cv::Mat& background, const Skeleton& pose,
                        const BodyModel* model) {
  cv::Mat img;
  if (background.empty())
    img = cv::Mat::zeros(camera.height, camera.width, CV_8UC3);
  else if (background.channels() == 1)
    cv::cvtColor(background / 3, img, cv::COLOR_GRAY2BGR);
  else
    img = background.clone();
  if (pose.empty()) return img;

  if (model && pose.complete()) {
    cv::Mat fill = img.clone();
    std::vector<std::vector<cv::Point>> hulls(kNumParts + 1);
    for (const ModelPoint& p : model->sampleSurface(pose, 0.03)) {
      if (camera.toCamera(p.position).z() <= 0) continue;
      if (const auto px = camera.project(p.position)) hulls[idx(p.part)].push_back(pixel(*px));
    }
    for (int part = 1; part <= kNumParts; ++part) {
      if (hulls[part].size() < 3) continue;
      std::vector<cv::Point> hull;
      cv::convexHull(hulls[part], hull);
      cv::fillConvexPoly(fill, hull, cv::Scalar(200, 120, 255), cv::LINE_AA);
      cv::polylines(img, hull, true, cv::Scalar(200, 120, 255), 1, cv::LINE_AA);
    }
    cv::addWeighted(fill, 0.25, img, 0.75, 0, img);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const Joint joint = static_cast<Joint>(j);
    const Joint parent = jointParent(joint);
    if (!pose.has(joint) || !pose.has(parent)) continue;
    if (camera.toCamera(pose[joint]).z() <= 0 || camera.toCamera(pose[parent]).z() <= 0) continue;
    const auto a = camera.project(pose[joint]), b = camera.project(pose[parent]);
    if (!a || !b) continue;
    cv::line(img, pixel(*a), pixel(*b), sideColour(joint), 2, cv::LINE_AA);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const Joint joint = static_cast<Joint>(j);
    if (!pose.has(joint) || camera.toCamera(pose[joint]).z() <= 0) continue;
    if (const auto a = camera.project(pose[joint]))
      cv::circle(img, pixel(*a), 3, cv::Scalar(0, 0, 255), cv::FILLED, cv::LINE_AA);
  }
  return img;
}

}  // namespace voxcap

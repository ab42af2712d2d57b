#pragma once
// Silhouette rays: viewing rays through the subject's pixels, one per cell of a grid laid over
// every camera's silhouette. The articulated fit asks the model to cross each of them, that is, to
// cover every silhouette (ours, beyond the paper; docs/method.md, "Silhouette term").
//
// Why rays and not only voxels: four or three cameras carve a visual hull with phantom volume, a
// wedge beside the body that lies inside every silhouette. A forearm moved into it explains as many
// voxels as the true one, often more, so a voxel-only cost cannot tell them apart; but the true
// forearm's own pixels, in a camera that sees it clear of the body, are then crossed by no part of
// the model. Rays come from the masks, not from the voxels, so that a limb reaching past the carved
// volume's edge still has its pixels.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "voxcap/core/camera.h"

namespace voxcap {

// One ray per grid cell whose centre pixel is in the mask (CV_8UC1, non-zero: subject; an empty
// Mat: camera left out), through that pixel's centre. The square cells are sized so that about
// `max_rays` of them fall inside the masks of all cameras together.
std::vector<Ray> silhouetteRays(const std::vector<Camera>& cameras,
                                const std::vector<cv::Mat>& masks, int max_rays = 800);

// Distance between the segment [a, b] and the whole line through ray.origin along ray.direction
// (unit). With `closest`, also the segment's point nearest the line, and with `away` the unit
// vector from the line to it, square to the line: the distance's gradient with respect to where
// that segment point is (zero where segment and line meet).
double segmentRayDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Ray& ray,
                          Eigen::Vector3d* closest = nullptr, Eigen::Vector3d* away = nullptr);

}  // namespace voxcap

#pragma once
// A pose drawn over a camera's image (colour frame or silhouette): the body model's cylinders as
// translucent outlines (each the convex hull of its projected surface samples) and the skeleton
// (left side green, right side blue, centre yellow; joints red). Projection uses the camera's full
// model, distortion included.

#include <opencv2/core.hpp>

#include "voxcap/core/body_model.h"
#include "voxcap/core/camera.h"
#include "voxcap/core/skeleton.h"

namespace voxcap {

// `background`: CV_8UC3 colour or CV_8UC1 mask (drawn dimmed). Returns a new BGR image. Joints or
// parts behind the camera are left out; `model` may be null (skeleton only).
cv::Mat drawPoseOverlay(const Camera& camera, const cv::Mat& background, const Skeleton& pose,
                        const BodyModel* model);

}  // namespace voxcap

#pragma once
// Paper Sec. 3.1, Step 1: a 2D skeleton from one silhouette.
//  - distance transform of the silhouette (Eq. (1), cv::distanceTransform);
//  - the torso: pixels whose DT value exceeds a fraction of the maximum (a constant threshold, as
//  the
//    paper notes the torso's DT value varies little between people);
//  - PCA of the torso pixels: v1 (main axis, oriented towards the feet) and v2;
//  - P_dt_max, the root prior P_root2d = P_dt_max + L_torso * v1, refined by the rectangle
//    constraint: the rectangle Rect(P_dt_max, P, delta) grows down the torso axis while its rows
//    stay filled by the silhouette; the first row that is not (the gap between the legs) is the
//    crotch;
//  - the 2D joints from the remaining pixels projected on v1 and v2 with body-proportion priors.
// Sides: side 0 is the +v2 side, with v2 pointing to the image's right; which of the subject's
// sides that is is decided later, in 3D.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>

namespace voxcap {

struct Skeleton2dOptions {
  double torso_threshold = 0.5;  // torso = DT > this fraction of the DT maximum
  double row_fill = 0.85;        // a rectangle row below this silhouette fill ends the torso
};

struct Skeleton2d {
  bool ok = false;
  std::string reason;  // why not, when !ok

  cv::Mat silhouette;  // cleaned: largest component, holes filled
  cv::Mat dt;          // CV_32F distance transform
  cv::Mat torso_mask;  // CV_8U
  double dt_max = 0, height_px = 0;
  Eigen::Vector2d p_dt_max, mean, v1, v2;
  Eigen::Vector2d root_prior, root, neck, head, head_top;
  Eigen::Vector2d shoulder[2], elbow[2], wrist[2], hand_tip[2], hip[2], knee[2], ankle[2], sole[2];
  double spread = 0;  // how spread out the body is in this view (the view-choice score)
};

// Largest connected component with its holes filled.
cv::Mat cleanSilhouette(const cv::Mat& mask);

Skeleton2d extractSkeleton2d(const cv::Mat& mask, const Skeleton2dOptions& options = {});

}  // namespace voxcap

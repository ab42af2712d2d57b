#pragma once
// Paper Sec. 3.1, Step 2: the adaptive 10-region model (a quadrilateral per body part, built from
// the 2D joints) and the classification of every silhouette pixel to the nearest region:
//   SL(p) = n  if  D(p, I_n) = min { D(p, I_1), ..., D(p, I_10) }        (Eq. 2)
//   D(p, I_n) = min_k d(p, L_k)  over the four edges L_k of region I_n   (Eq. 3)
// Where regions overlap, D is taken as negative inside a region (minus the distance to its nearest
// edge), so a pixel inside two regions goes to the one it is deeper in.
// Side 0 of the 2D skeleton is labelled as the subject's left; the 3D step may swap the sides.

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/init/skeleton2d.h"

namespace voxcap {

struct Region {
  std::array<Eigen::Vector2d, 4> corners;  // in order around the quadrilateral
  BodyPart part;
};

// How far (fraction of body height) the torso region reaches below the hip joints.
constexpr double kPelvisBelowHips = 0.03;

std::vector<Region> regionModel(const Skeleton2d& skeleton);

// Eq. (3) with the sign convention above.
double signedDistanceToRegion(const Eigen::Vector2d& p, const Region& region);

// Eq. (2) for every silhouette pixel: a CV_8UC1 image of BodyPart ids (0 outside the silhouette).
cv::Mat classifyPixels(const cv::Mat& silhouette, const std::vector<Region>& regions);

// For the dumps: the region outlines and 2D joints over the silhouette.
cv::Mat drawRegionOverlay(const Skeleton2d& skeleton, const std::vector<Region>& regions);

}  // namespace voxcap

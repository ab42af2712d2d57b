#include "voxcap/init/region_model.h"

#include <algorithm>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace voxcap {
namespace {

// A quadrilateral of half-width `half` around the segment a-b, extended by `extend` beyond both
// ends.
Region band(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double half, double extend,
            BodyPart part) {
  Eigen::Vector2d u = b - a;
  const double n = u.norm();
  u = n > 1e-9 ? Eigen::Vector2d(u / n) : Eigen::Vector2d(0, 1);
  const Eigen::Vector2d w(-u.y(), u.x());
  const Eigen::Vector2d a2 = a - extend * u, b2 = b + extend * u;
  return {{a2 + half * w, b2 + half * w, b2 - half * w, a2 - half * w}, part};
}

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double t = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-12), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

bool inside(const Eigen::Vector2d& p, const Region& r) {
  // Crossing test, valid for any simple quadrilateral.
  bool in = false;
  for (int i = 0, j = 3; i < 4; j = i++) {
    const Eigen::Vector2d &a = r.corners[i], &b = r.corners[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

}  // namespace

namespace {

// The regions' half-widths across their bones, fractions of the body's image height (Eq. 2's
// rectangles), and how far the torso's reaches past the shoulder and hip joints.
constexpr double kHeadHalfWidth = 0.065, kTorsoOutset = 0.03;
constexpr double kUpperArmHalfWidth = 0.035, kLowerArmHalfWidth = 0.03;
constexpr double kUpperLegHalfWidth = 0.05, kLowerLegHalfWidth = 0.04;

}  // namespace

std::vector<Region> regionModel(const Skeleton2d& s) {
  const double H = s.height_px;
  std::vector<Region> r;
  r.push_back(band(s.neck, s.head_top, kHeadHalfWidth * H, 0.0, BodyPart::Head));
  // Torso: shoulders to hips, a little wider than the joints, and reaching a little below the hip
  // joints, as the pelvis does.
  const Eigen::Vector2d out = kTorsoOutset * H * s.v2, down = kPelvisBelowHips * H * s.v1;
  r.push_back(
      {{s.shoulder[0] + out, s.hip[0] + out + down, s.hip[1] - out + down, s.shoulder[1] - out},
       BodyPart::Torso});
  const BodyPart upper_arm[2] = {BodyPart::LUpperArm, BodyPart::RUpperArm},
                 lower_arm[2] = {BodyPart::LLowerArm, BodyPart::RLowerArm};
  const BodyPart upper_leg[2] = {BodyPart::LUpperLeg, BodyPart::RUpperLeg},
                 lower_leg[2] = {BodyPart::LLowerLeg, BodyPart::RLowerLeg};
  for (int side = 0; side < 2; ++side) {
    r.push_back(
        band(s.shoulder[side], s.elbow[side], kUpperArmHalfWidth * H, 0.0, upper_arm[side]));
    r.push_back(
        band(s.elbow[side], s.hand_tip[side], kLowerArmHalfWidth * H, 0.0, lower_arm[side]));
    r.push_back(band(s.hip[side], s.knee[side], kUpperLegHalfWidth * H, 0.0, upper_leg[side]));
    r.push_back(band(s.knee[side], s.sole[side], kLowerLegHalfWidth * H, 0.0, lower_leg[side]));
  }
  return r;
}

double signedDistanceToRegion(const Eigen::Vector2d& p, const Region& region) {
  double d = std::numeric_limits<double>::max();
  for (int k = 0; k < 4; ++k)
    d = std::min(d, segmentDistance(p, region.corners[k], region.corners[(k + 1) % 4]));
  return inside(p, region) ? -d : d;
}

// Eq. (3): each silhouette pixel takes the label of the region at the least signed distance. A
// pixel outside a region's bounding box is outside the region, at least as far from it as from the
// box, so a region whose box is farther than the best so far is skipped (inside the box nothing is
// skipped: regions overlap, and the distance there may be negative). The labels are those of the
// full search.
cv::Mat classifyPixels(const cv::Mat& silhouette, const std::vector<Region>& regions) {
  cv::Mat labels = cv::Mat::zeros(silhouette.size(), CV_8UC1);
  std::vector<Eigen::AlignedBox2d> boxes;
  for (const Region& r : regions) {
    Eigen::AlignedBox2d b;
    for (const Eigen::Vector2d& c : r.corners) b.extend(c);
    boxes.push_back(b);
  }
  const cv::Rect box = cv::boundingRect(silhouette);  // only its pixels are labelled
  for (int y = box.y; y < box.y + box.height; ++y) {
    const uchar* in = silhouette.ptr<uchar>(y);
    uchar* out = labels.ptr<uchar>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (!in[x]) continue;
      const Eigen::Vector2d p(x, y);
      double best = std::numeric_limits<double>::max();
      for (std::size_t k = 0; k < regions.size(); ++k) {
        const double outside = boxes[k].exteriorDistance(p);
        if (outside > 0 && outside > best + 1e-9) continue;
        const double d = signedDistanceToRegion(p, regions[k]);
        if (d < best) best = d, out[x] = static_cast<uchar>(idx(regions[k].part));
      }
    }
  }
  return labels;
}

cv::Mat drawRegionOverlay(const Skeleton2d& s, const std::vector<Region>& regions) {
  cv::Mat img;
  cv::cvtColor(s.silhouette / 3, img, cv::COLOR_GRAY2BGR);
  auto pt = [](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
  };
  for (const Region& r : regions)
    for (int k = 0; k < 4; ++k)
      cv::line(img, pt(r.corners[k]), pt(r.corners[(k + 1) % 4]), cv::Scalar(0, 200, 255), 1);
  for (const Eigen::Vector2d& p : {s.head, s.neck, s.root, s.p_dt_max})
    cv::circle(img, pt(p), 3, cv::Scalar(0, 0, 255), cv::FILLED);
  for (int side = 0; side < 2; ++side)
    for (const Eigen::Vector2d& p :
         {s.shoulder[side], s.elbow[side], s.wrist[side], s.hip[side], s.knee[side], s.ankle[side]})
      cv::circle(img, pt(p), 3, side == 0 ? cv::Scalar(0, 255, 0) : cv::Scalar(255, 80, 0),
                 cv::FILLED);
  cv::circle(img, pt(s.root_prior), 4, cv::Scalar(255, 255, 255), 1);
  return img;
}

}  // namespace voxcap

#include "voxcap/init/skeleton2d.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "voxcap/core/principal_axis.h"

namespace voxcap {

namespace {

// The mask's non-zero pixels' bounding box with a margin of two zero pixels (clipped to the image).
// Every whole-image step of Step 1 runs on this box alone and gives what it gives on the whole
// image: outside the box the mask is zero, and no step of cv::distanceTransform's 5x5 mask (at most
// two pixels in each direction) crosses the two-pixel margin without landing on a zero pixel. A
// mask of 656x490 pixels holds a subject of ~150x300: four views' Step 1 goes from ~16 ms to a few.
cv::Rect subjectBox(const cv::Mat& mask) {
  const cv::Rect box = cv::boundingRect(mask);
  const int m = 2;
  return cv::Rect(box.x - m, box.y - m, box.width + 2 * m, box.height + 2 * m) &
         cv::Rect(0, 0, mask.cols, mask.rows);
}

// cleanSilhouette on the subject's box: the same size as `crop`.
cv::Mat cleanCrop(const cv::Mat& crop) {
  cv::Mat bin = crop > 0, labels, stats, centroids;
  cv::Mat out = cv::Mat::zeros(crop.size(), CV_8UC1);
  if (crop.empty()) return out;
  const int n = cv::connectedComponentsWithStats(bin, labels, stats, centroids, 8, CV_32S);
  if (n <= 1) return out;
  int best = 1;
  for (int i = 2; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  cv::Mat largest = labels == best;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(largest, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::drawContours(out, contours, -1, cv::Scalar(255), cv::FILLED);
  return out;
}

// A full-size image of `type`, zero but for `crop` copied into `box`.
cv::Mat embed(const cv::Mat& crop, const cv::Rect& box, cv::Size size, int type) {
  cv::Mat out = cv::Mat::zeros(size, type);
  if (!crop.empty()) crop.copyTo(out(box));
  return out;
}

}  // namespace

cv::Mat cleanSilhouette(const cv::Mat& mask) {
  const cv::Rect box = subjectBox(mask);
  return embed(cleanCrop(mask(box)), box, mask.size(), CV_8UC1);
}

namespace {

struct Pixel {
  Eigen::Vector2d p;
  double a, b;  // along v1 and v2 from the PCA mean
};

// Mean of the pixels whose distance to `from` lies in [lo, hi]; `fallback` if none.
Eigen::Vector2d ringMean(const std::vector<const Pixel*>& px, const Eigen::Vector2d& from,
                         double lo, double hi, const Eigen::Vector2d& fallback) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (const Pixel* q : px) {
    const double d = (q->p - from).norm();
    if (d >= lo && d <= hi) sum += q->p, ++n;
  }
  return n > 3 ? Eigen::Vector2d(sum / n) : fallback;
}

// Step 1's proportions and limits. Lengths are fractions of the body's image height H (head top to
// soles), after Drillis & Contini where they are body proportions; distances across the torso axis
// are also in H unless they scale with the distance transform's maximum (dt_max, the torso's
// half-width).
constexpr double kHeadTopDt =
    0.6;  // head top: the highest pixel within this many dt_max of the axis
constexpr double kMinBodyPixels =
    40;                               // an image height under this many pixels is too small to read
constexpr double kTorsoPrior = 0.19;  // L_torso: chest (DT maximum) to root, the paper's prior
constexpr double kRectHalfWidthDt = 0.5;  // delta of the paper's rectangle constraint, in dt_max
constexpr double kRectRowsTorso = 1.8;    // rows of the rectangle walked down, in L_torso
constexpr double kCrotchSearchStart =
    0.3;  // the crotch is looked for from this far down, in L_torso
constexpr double kRootAboveCrotch = 0.06;  // the root sits this far above the crotch
constexpr double kLegHoleHalfWidth =
    0.15;                               // holes this far across the axis count as between the legs
constexpr double kNeckBelowTop = 0.17;  // neck joint below the head top
constexpr double kHeadBelowTop = 0.07;  // head centre below the head top
constexpr double kShoulderBelowNeck = 0.02;
constexpr double kShoulderHalfSpan = 0.105;  // shoulder joints either side of the axis
constexpr double kHipHalfSpan = 0.05;        // hip joints either side of the axis
constexpr double kTorsoHalfDt = 1.1;  // the torso's half-width, in dt_max: pixels past it are arms
constexpr double kRaisedArmOut = 0.13;  // above the neck, pixels this far out are raised arms
constexpr double kLowArmOut = 0.17;     // below the root, pixels this far out are a hand
constexpr double kLegBelowRoot = 0.04;  // leg pixels start this far below the root
constexpr int kMinArmPixels = 40, kMinLegPixels = 60;  // pixels an arm and a leg need in a view
constexpr double kHandClearOfTorso =
    0.04;                              // the hand's tip must lie this far out past the torso's side
constexpr double kMinArmReach = 0.22;  // shoulder to hand tip, at least
constexpr double kWristOfReach =
    0.332 / 0.432;  // shoulder-wrist over shoulder-fingertip (Drillis & Contini)
constexpr double kUpperArmMin = 0.16, kUpperArmMax = 0.21;  // the elbow's ring around the shoulder
constexpr double kAnkleOfReach = 0.491 / 0.530;             // hip-ankle over hip-sole
constexpr double kThighMin = 0.22, kThighMax = 0.27;        // the knee's ring around the hip
constexpr double kMinFeetApart = 0.05;                      // the soles across the axis, at least

// How far below the root an arm's pixels may reach, in body heights.
constexpr double kArmBelowRoot = 0.2;
// The largest hole between the legs below the crotch that is not taken for crossed legs, in body
// heights squared (0.0005 H^2: 20 pixels for a body 200 pixels tall; specks of mask noise pass).
constexpr double kMaxLegHole = 0.0005;

}  // namespace

Skeleton2d extractSkeleton2d(const cv::Mat& mask, const Skeleton2dOptions& opt) {
  Skeleton2d s;
  const cv::Rect box = subjectBox(mask);
  const cv::Mat silhouette = cleanCrop(mask(box));  // box coordinates from here on
  const Eigen::Vector2d corner(box.x, box.y);
  s.silhouette = embed(silhouette, box, mask.size(), CV_8UC1);
  const int area = silhouette.empty() ? 0 : cv::countNonZero(silhouette);
  if (area < 400) {
    s.reason = "silhouette too small (" + std::to_string(area) + " pixels)";
    return s;
  }
  // Eq. (1): D(p) = min { d(p, q) | I(q) = 0 }.
  cv::Mat dt;
  cv::distanceTransform(silhouette, dt, cv::DIST_L2, cv::DIST_MASK_5);
  cv::Point at_max;
  cv::minMaxLoc(dt, nullptr, &s.dt_max, nullptr, &at_max);
  s.p_dt_max = corner + Eigen::Vector2d(at_max.x, at_max.y);
  const cv::Mat torso_mask = dt > opt.torso_threshold * s.dt_max;
  s.dt = embed(dt, box, mask.size(), CV_32FC1);
  s.torso_mask = embed(torso_mask, box, mask.size(), CV_8UC1);

  // PCA of the torso pixels.
  std::vector<cv::Point> torso_px;
  cv::findNonZero(torso_mask, torso_px);
  std::vector<Eigen::Vector2d> torso;
  torso.reserve(torso_px.size());
  for (const cv::Point& p : torso_px) torso.emplace_back(p.x + box.x, p.y + box.y);
  const PrincipalAxis2d pca = principalAxis(torso);
  const Eigen::Vector2d mean = pca.mean;
  s.mean = mean;
  s.v1 = pca.axis;
  if (s.v1.y() < 0) s.v1 = -s.v1;  // towards the feet (cameras are upright)
  s.v2 = Eigen::Vector2d(-s.v1.y(), s.v1.x());
  if (s.v2.x() < 0) s.v2 = -s.v2;  // towards the image's right

  std::vector<Pixel> pixels;
  pixels.reserve(area);
  for (int y = 0; y < silhouette.rows; ++y) {
    const uchar* row = silhouette.ptr<uchar>(y);
    for (int x = 0; x < silhouette.cols; ++x)
      if (row[x]) {
        const Eigen::Vector2d p = corner + Eigen::Vector2d(x, y);
        pixels.push_back({p, (p - mean).dot(s.v1), (p - mean).dot(s.v2)});
      }
  }
  const double a_dt = (s.p_dt_max - mean).dot(s.v1), b_dt = (s.p_dt_max - mean).dot(s.v2);
  auto point = [&](double a, double b) -> Eigen::Vector2d { return mean + a * s.v1 + b * s.v2; };

  // Head top (the highest pixel near the axis) and soles (the lowest pixel): the body's image
  // height.
  double a_top = 1e9, a_bottom = -1e9;
  for (const Pixel& q : pixels) {
    if (std::fabs(q.b - b_dt) < kHeadTopDt * s.dt_max) a_top = std::min(a_top, q.a);
    a_bottom = std::max(a_bottom, q.a);
  }
  const double H = a_bottom - a_top;
  s.height_px = H;
  if (H < kMinBodyPixels) {
    s.reason = "body too small in this view";
    return s;
  }
  // Paper: P_root2d = P_dt_max + L_torso * v1, with L_torso the chest-to-root length prior.
  const double L_torso = kTorsoPrior * H;
  s.root_prior = s.p_dt_max + L_torso * s.v1;

  // Rectangle constraint: rows of Rect(P_dt_max, P, delta) across the torso axis, walking down.
  const double delta = kRectHalfWidthDt * s.dt_max;
  const int rows = static_cast<int>(std::ceil(kRectRowsTorso * L_torso)) + 1;
  std::vector<int> filled(rows, 0);
  for (const Pixel& q : pixels) {
    const int r = static_cast<int>(std::floor(q.a - a_dt));
    if (r >= 0 && r < rows && std::fabs(q.b - b_dt) <= delta) ++filled[r];
  }
  const double width = 2 * delta + 1;
  int crotch = -1;
  for (int r = static_cast<int>(kCrotchSearchStart * L_torso); r < rows; ++r)
    if (filled[r] < opt.row_fill * width) {
      crotch = r;
      break;
    }
  if (crotch < 0) {
    s.reason = "legs not apart: no gap below the torso";
    return s;
  }
  const double a_root = a_dt + crotch - kRootAboveCrotch * H;
  // Legs that cross in the image (a walker seen from the side or at an angle) close a hole between
  // them below the crotch, which cleaning filled. Step 1 gives each image side of the torso axis
  // one leg, which would then be half of each.
  {
    const cv::Mat holes = silhouette & ~(mask(box) > 0);
    std::vector<cv::Point> hole_pixels;
    cv::findNonZero(holes, hole_pixels);
    int below_crotch = 0;
    for (const cv::Point& q : hole_pixels) {
      const Eigen::Vector2d p = corner + Eigen::Vector2d(q.x, q.y);
      if ((p - mean).dot(s.v1) > a_root &&
          std::fabs((p - mean).dot(s.v2) - b_dt) < kLegHoleHalfWidth * H)
        ++below_crotch;
    }
    if (below_crotch > kMaxLegHole * H * H) {
      s.reason = "the legs cross in this view (a hole between them below the crotch)";
      return s;
    }
  }
  s.root = point(a_root, b_dt);
  s.head_top = point(a_top, b_dt);
  s.neck = point(a_top + kNeckBelowTop * H, b_dt);
  s.head = point(a_top + kHeadBelowTop * H, b_dt);
  const double a_neck = a_top + kNeckBelowTop * H;
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    s.shoulder[side] = point(a_neck + kShoulderBelowNeck * H, b_dt + sign * kShoulderHalfSpan * H);
    s.hip[side] = point(a_root, b_dt + sign * kHipHalfSpan * H);
  }

  // Remaining pixels: arms beside the torso (above the root) or far out (below it), legs below.
  const double torso_half = kTorsoHalfDt * s.dt_max;
  std::vector<const Pixel*> arm[2], leg[2];
  for (const Pixel& q : pixels) {
    const double b = q.b - b_dt;
    const int side = b >= 0 ? 0 : 1;
    if (q.a < a_neck) {
      if (std::fabs(b) > kRaisedArmOut * H)
        arm[side].push_back(&q);  // raised arms, clear of head and shoulders
    } else if (q.a < a_root) {
      if (std::fabs(b) > torso_half) arm[side].push_back(&q);
    } else if (std::fabs(b) > kLowArmOut * H && q.a < a_root + kArmBelowRoot * H) {
      // Far out below the root: a hand hanging or held out, whose fingertips end some 0.15 H below
      // the root; further down it is a leg stepping out sideways in the image.
      arm[side].push_back(&q);
    } else if (q.a > a_root + kLegBelowRoot * H) {
      leg[side].push_back(&q);
    }
  }
  double separation = 0;
  for (int side = 0; side < 2; ++side) {
    const char* name = side == 0 ? "image-right" : "image-left";
    if (arm[side].size() < kMinArmPixels) {
      s.reason = std::string("the ") + name + " arm is not separated from the torso";
      return s;
    }
    if (leg[side].size() < kMinLegPixels) {
      s.reason = std::string("the ") + name + " leg is not separated";
      return s;
    }
    // Arm: the farthest pixel from the shoulder is the hand's tip.
    const Pixel* tip = arm[side].front();
    for (const Pixel* q : arm[side])
      if ((q->p - s.shoulder[side]).norm() > (tip->p - s.shoulder[side]).norm()) tip = q;
    s.hand_tip[side] = tip->p;
    const double reach = (tip->p - s.shoulder[side]).norm();
    // The hand must stand out from the torso's side, or the arm is not really separated.
    if (std::fabs((tip->p - mean).dot(s.v2) - b_dt) < torso_half + kHandClearOfTorso * H) {
      s.reason = std::string("the ") + name + " hand is not away from the torso";
      return s;
    }
    if (reach < kMinArmReach * H) {
      s.reason = std::string("the ") + name + " arm is too short in this view";
      return s;
    }
    s.wrist[side] = s.shoulder[side] + (tip->p - s.shoulder[side]) * kWristOfReach;
    s.elbow[side] = ringMean(arm[side], s.shoulder[side], kUpperArmMin * H, kUpperArmMax * H,
                             0.5 * (s.shoulder[side] + s.wrist[side]));
    // Leg: the lowest pixel is the sole; knee on the ring of thigh length around the hip.
    const Pixel* low = leg[side].front();
    for (const Pixel* q : leg[side])
      if (q->a > low->a) low = q;
    s.sole[side] = low->p;
    s.ankle[side] = s.hip[side] + (low->p - s.hip[side]) * kAnkleOfReach;
    s.knee[side] = ringMean(leg[side], s.hip[side], kThighMin * H, kThighMax * H,
                            0.5 * (s.hip[side] + s.ankle[side]));
    separation += std::fabs((tip->p - mean).dot(s.v2)) + std::fabs((low->p - mean).dot(s.v2));
  }
  if (std::fabs((s.sole[0] - s.sole[1]).dot(s.v2)) < kMinFeetApart * H) {
    s.reason = "feet too close together";
    return s;
  }
  s.spread = separation / H;
  s.ok = true;
  return s;
}

}  // namespace voxcap

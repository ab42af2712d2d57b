#include "voxcap/silhouette/view_consistency.h"

#include <algorithm>
#include <cmath>

#include "voxcap/core/parallel.h"

namespace voxcap {
namespace {

// Whether any pixel of `m` in `r` is set: a plain loop, as it runs for every block of every view
// (a ROI header per block cost more than the test).
bool anySet(const cv::Mat& m, const cv::Rect& r) {
  for (int y = r.y; y < r.y + r.height; ++y) {
    const uchar* row = m.ptr<uchar>(y);
    for (int x = r.x; x < r.x + r.width; ++x)
      if (row[x]) return true;
  }
  return false;
}

// The ray's stretch inside the box, [t0, t1] (false when it misses it).
bool clipToBox(const Ray& ray, const Box3d& box, double& t0, double& t1) {
  t0 = 0.0;
  t1 = 1e9;
  for (int k = 0; k < 3; ++k) {
    const double d = ray.direction[k], o = ray.origin[k];
    if (std::abs(d) < 1e-12) {
      if (o < box.min[k] || o > box.max[k]) return false;
      continue;
    }
    double a = (box.min[k] - o) / d, b = (box.max[k] - o) / d;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1;
}

}  // namespace

long resolveDoubts(const Rig& rig, const Box3d& volume, std::vector<cv::Mat>& masks,
                   const std::vector<cv::Mat>& doubts, const ViewConsistencyOptions& o,
                   const std::vector<cv::Mat>& unknown) {
  const int n = static_cast<int>(rig.cameras.size());
  // The others' views are read as they were before any camera's doubts were resolved.
  const std::vector<cv::Mat> certain = [&] {
    std::vector<cv::Mat> out(masks.size());
    for (std::size_t c = 0; c < masks.size(); ++c) out[c] = masks[c].clone();
    return out;
  }();
  auto has = [](const std::vector<cv::Mat>& m, int k, const Eigen::Vector2i& q) {
    return k < static_cast<int>(m.size()) && !m[k].empty() && m[k].at<uchar>(q.y(), q.x());
  };
  // What camera k says of a world point: the person, doubted, no evidence, or neither (or out of
  // its view).
  enum Say { kNo, kDoubt, kUnknown, kPerson };
  auto says = [&](int k, const Eigen::Vector3d& x) {
    const auto p = rig.cameras[k].project(x);
    if (!p || !rig.cameras[k].inImage(*p)) return kNo;
    const Eigen::Vector2i q = Camera::pixelOf(*p);
    if (certain[k].at<uchar>(q.y(), q.x())) return kPerson;
    if (has(unknown, k, q)) return kUnknown;
    if (has(doubts, k, q)) return kDoubt;
    return kNo;
  };
  std::vector<long> turned(n, 0);
  parallelFor(n, [&](int c) {
    if (masks[c].empty()) return;
    // The pixels this camera doubts: its shadows without texture and its unknown pixels.
    cv::Mat doubted;
    if (!doubts[c].empty()) doubted = doubts[c].clone();
    if (c < static_cast<int>(unknown.size()) && !unknown[c].empty())
      doubted = doubted.empty() ? unknown[c].clone() : (doubted | unknown[c]);
    if (doubted.empty()) return;
    const Camera& cam = rig.cameras[c];
    const int s = std::max(1, o.stride);
    for (int y = 0; y < doubted.rows; y += s)
      for (int x = 0; x < doubted.cols; x += s) {
        const cv::Rect block = cv::Rect(x, y, s, s) & cv::Rect(0, 0, doubted.cols, doubted.rows);
        if (!anySet(doubted, block)) continue;
        const Ray ray = cam.ray({x + 0.5 * (s - 1), y + 0.5 * (s - 1)});
        double t0 = 0, t1 = 0;
        if (!clipToBox(ray, volume, t0, t1)) continue;
        bool person = false;
        for (double t = t0; t <= t1 && !person; t += o.step) {
          const Eigen::Vector3d point = ray.origin + t * ray.direction;
          if (point.z() < o.floor_clearance) continue;
          bool all = true, sure = false, blind = true;
          for (int k = 0; k < n && all; ++k) {
            if (k == c || certain[k].empty()) continue;
            const Say v = says(k, point);
            all = v != kNo;
            sure = sure || v == kPerson;
            blind = blind && v == kUnknown;
          }
          person = all && (sure || blind);
        }
        if (!person) continue;
        cv::Mat target = masks[c](block);
        target.setTo(255, doubted(block));
        turned[c] += cv::countNonZero(doubted(block));
      }
  });
  long total = 0;
  for (long t : turned) total += t;
  return total;
}

}  // namespace voxcap

#include "voxcap/silhouette/view_consistency.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "voxcap/core/parallel.h"

namespace voxcap {
namespace {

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

// Where camera k says anything but "no": a rectangle in its normalised coordinates (x/z, y/z)
// that holds every such pixel. A point outside it is "no" to camera k, so no point of a ray
// outside it need be tried.
struct Window {
  double x0 = 0, x1 = -1, y0 = 0, y1 = -1;  // empty when x1 < x0
};

// The pixels drawn along the bounding rectangle's border, for a lens whose distortion bends it.
constexpr int kWindowBorderSamples = 16;

Window windowOf(const Camera& cam, const cv::Mat& verdicts) {
  Window w;
  const cv::Rect r = cv::boundingRect(verdicts);  // the non-zero ("no" is 0) pixels
  if (r.empty()) return w;
  // The rectangle's outer edges, a pixel beyond them for the rounding of a projection.
  const double u0 = r.x - 1.0, u1 = r.x + r.width, v0 = r.y - 1.0, v1 = r.y + r.height;
  w.x0 = w.y0 = std::numeric_limits<double>::max();
  w.x1 = w.y1 = std::numeric_limits<double>::lowest();
  auto take = [&](double u, double v) {
    const Eigen::Vector2d n = cam.undistortPixel({u, v});
    w.x0 = std::min(w.x0, n.x()), w.x1 = std::max(w.x1, n.x());
    w.y0 = std::min(w.y0, n.y()), w.y1 = std::max(w.y1, n.y());
  };
  // Without distortion the corners bound it; with it, the border's image does (a lens maps the
  // rectangle's inside inside its border's image), sampled and padded by another pixel.
  const int k = cam.hasDistortion() ? kWindowBorderSamples : 1;
  for (int i = 0; i <= k; ++i) {
    const double a = static_cast<double>(i) / k;
    take(u0 + a * (u1 - u0), v0), take(u0 + a * (u1 - u0), v1);
    take(u0, v0 + a * (v1 - v0)), take(u1, v0 + a * (v1 - v0));
  }
  if (cam.hasDistortion()) {
    const double px = 1.0 / cam.K(0, 0), py = 1.0 / cam.K(1, 1);
    w.x0 -= px, w.x1 += px, w.y0 -= py, w.y1 += py;
  }
  return w;
}

// [lo, hi] narrowed to where p + t q >= 0.
void keepNonNegative(double p, double q, double& lo, double& hi) {
  if (std::abs(q) < 1e-12) {
    if (p < 0) hi = lo - 1;
    return;
  }
  if (q > 0)
    lo = std::max(lo, -p / q);
  else
    hi = std::min(hi, -p / q);
}

// [lo, hi] narrowed to where the point a + t b (camera coordinates) lies in front of the camera
// and inside its window.
void clipToWindow(const Window& w, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double& lo,
                  double& hi) {
  if (w.x1 < w.x0) {
    hi = lo - 1;
    return;
  }
  keepNonNegative(a.z(), b.z(), lo, hi);
  // With z > 0, x / z >= x0 is x - x0 z >= 0, and so on.
  keepNonNegative(a.x() - w.x0 * a.z(), b.x() - w.x0 * b.z(), lo, hi);
  keepNonNegative(w.x1 * a.z() - a.x(), w.x1 * b.z() - b.x(), lo, hi);
  keepNonNegative(a.y() - w.y0 * a.z(), b.y() - w.y0 * b.z(), lo, hi);
  keepNonNegative(w.y1 * a.z() - a.y(), w.y1 * b.z() - b.y(), lo, hi);
}

}  // namespace

long resolveDoubts(const Rig& rig, const Box3d& volume, std::vector<cv::Mat>& masks,
                   const std::vector<cv::Mat>& doubts, const ViewConsistencyOptions& o,
                   const std::vector<cv::Mat>& unknown, const std::vector<cv::Mat>& shadows) {
  const int n = static_cast<int>(rig.cameras.size());
  // What camera k says of a world point: the person, doubted, no evidence, or neither (or out of
  // its view). Read from one image of verdicts per camera, as its masks were before any camera's
  // doubts were resolved.
  enum Say : uchar { kNo, kDoubt, kUnknown, kPerson };
  auto given = [](const std::vector<cv::Mat>& m, int k) {
    return k < static_cast<int>(m.size()) && !m[k].empty();
  };
  std::vector<cv::Mat> verdicts(n);
  for (int k = 0; k < n; ++k) {
    if (masks[k].empty()) continue;
    verdicts[k] = cv::Mat(masks[k].size(), CV_8UC1, cv::Scalar(kNo));
    if (given(doubts, k)) verdicts[k].setTo(kDoubt, doubts[k]);
    if (given(unknown, k)) verdicts[k].setTo(kUnknown, unknown[k]);
    verdicts[k].setTo(kPerson, masks[k]);
  }
  std::vector<Window> windows(n);
  parallelFor(n, [&](int k) {
    if (!verdicts[k].empty()) windows[k] = windowOf(rig.cameras[k], verdicts[k]);
  });
  std::vector<char> distorted(n);
  for (int k = 0; k < n; ++k) distorted[k] = rig.cameras[k].hasDistortion();
  // What camera k says of a point given in its own coordinates (Camera::project's steps), or,
  // for a camera without distortion, in its homogeneous pixel coordinates (K x_cam).
  auto says = [&](int k, const Eigen::Vector3d& x) {
    const Camera& cam = rig.cameras[k];
    if (x.z() <= 0.0) return kNo;
    const double w = 1.0 / x.z();
    const Eigen::Vector2d p =
        distorted[k] ? *cam.projectFromCamera(x) : Eigen::Vector2d(x.x() * w, x.y() * w);
    if (!cam.inImage(p)) return kNo;
    // In the image, p + 0.5 is positive: the cast floors it (Camera::pixelOf).
    const int u = static_cast<int>(p.x() + 0.5), v = static_cast<int>(p.y() + 0.5);
    return static_cast<Say>(verdicts[k].ptr<uchar>(v)[u]);
  };
  // Whether camera c's ray meets the floor inside the volume where every other camera that sees
  // the spot calls it shadow (and at least one sees it).
  auto onShadowedFloor = [&](int c, const Ray& ray) {
    if (ray.direction.z() >= 0) return false;
    const Eigen::Vector3d floor = ray.origin - ray.origin.z() / ray.direction.z() * ray.direction;
    if (floor.x() < volume.min.x() || floor.y() < volume.min.y() || floor.x() > volume.max.x() ||
        floor.y() > volume.max.y())
      return false;
    int seen = 0;
    for (int k = 0; k < n; ++k) {
      if (k == c || !given(shadows, k)) continue;
      const auto p = rig.cameras[k].project(floor);
      if (!p || !rig.cameras[k].inImage(*p)) continue;
      const Eigen::Vector2i q = Camera::pixelOf(*p);
      if (!shadows[k].at<uchar>(q.y(), q.x())) return false;
      ++seen;
    }
    return seen > 0;
  };
  std::vector<long> turned(n, 0);
  parallelFor(n, [&](int c) {
    if (masks[c].empty()) return;
    // The pixels this camera doubts: its shadows without texture and its unknown pixels.
    cv::Mat doubted;
    if (given(doubts, c)) doubted = doubts[c];
    if (given(unknown, c)) doubted = doubted.empty() ? unknown[c] : (doubted | unknown[c]);
    if (doubted.empty()) return;
    const Camera& cam = rig.cameras[c];
    const int s = std::max(1, o.stride);
    // The other cameras, the last to see no person first: along a ray it is often the next
    // point's too, and one camera that sees none decides the point.
    std::vector<int> order;
    for (int k = 0; k < n; ++k)
      if (k != c && !verdicts[k].empty()) order.push_back(k);
    // Each ray in each camera's coordinates (homogeneous pixels without distortion): origin and
    // direction, the point at t is a + t b.
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> along(n);
    // The blocks of s x s pixels that hold a doubted pixel, each once: a row of blocks is read
    // through the OR of its s pixel rows, which costs less than listing every doubted pixel. Each
    // block's verdict is its own, so the order they are decided in changes nothing.
    std::vector<cv::Point> blocks;
    std::vector<uchar> any(doubted.cols);
    for (int y = 0; y < doubted.rows; y += s) {
      const uchar* row = doubted.ptr<uchar>(y);
      std::copy(row, row + doubted.cols, any.begin());
      for (int r = y + 1; r < std::min(y + s, doubted.rows); ++r) {
        const uchar* next = doubted.ptr<uchar>(r);
        for (int x = 0; x < doubted.cols; ++x) any[x] |= next[x];
      }
      for (int x = 0; x < doubted.cols; x += s)
        if (std::any_of(any.begin() + x, any.begin() + std::min(x + s, doubted.cols),
                        [](uchar v) { return v != 0; }))
          blocks.emplace_back(x, y);
    }
    for (const cv::Point& origin : blocks) {
      const int x = origin.x, y = origin.y;
      const cv::Rect block = cv::Rect(x, y, s, s) & cv::Rect(0, 0, doubted.cols, doubted.rows);
      const Ray ray = cam.ray({x + 0.5 * (s - 1), y + 0.5 * (s - 1)});
      double t0 = 0, t1 = 0;
      if (!clipToBox(ray, volume, t0, t1)) continue;
      if (o.floor_shadows && onShadowedFloor(c, ray)) continue;
      // The stretch that every other camera's window holds, above the floor clearance.
      double lo = t0, hi = t1;
      keepNonNegative(ray.origin.z() - o.floor_clearance, ray.direction.z(), lo, hi);
      for (int k : order) {
        const Camera& other = rig.cameras[k];
        Eigen::Vector3d a = other.toCamera(ray.origin);
        Eigen::Vector3d b = other.cam_from_world.rotation * ray.direction;
        clipToWindow(windows[k], a, b, lo, hi);
        if (!distorted[k]) a = other.K * a, b = other.K * b;
        along[k] = {a, b};
      }
      if (hi < lo) continue;
      bool person = false;
      // The points tried are those of the whole stretch [t0, t1], step apart, that fall in it.
      const double first = t0 + std::ceil((lo - t0) / o.step) * o.step;
      for (double t = first; t <= hi && !person; t += o.step) {
        if (ray.origin.z() + t * ray.direction.z() < o.floor_clearance) continue;
        bool all = true, sure = false, blind = true;
        for (std::size_t i = 0; i < order.size() && all; ++i) {
          const auto& [a, b] = along[order[i]];
          const Say v = says(order[i], a + t * b);
          all = v != kNo;
          sure = sure || v == kPerson;
          blind = blind && v == kUnknown;
          if (!all) std::rotate(order.begin(), order.begin() + i, order.begin() + i + 1);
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

#include "voxcap/silhouette/background_estimate.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "voxcap/core/error.h"
#include "voxcap/core/parallel.h"

namespace voxcap {
namespace {

// Pixels per metre at the volume's centre for camera `cam` (its mean focal length over depth).
double pixelsPerMetre(const Camera& cam, const Box3d& volume) {
  const double depth = std::max(0.1, cam.toCamera(0.5 * (volume.min + volume.max)).z());
  return 0.5 * (cam.K(0, 0) + cam.K(1, 1)) / depth;
}

// A cell stays in the hull when every view that sees it has it in its mask, or all but one when at
// least this many do: the masks against a ghosted background lose what the ghost hides, each view
// somewhere else, and three views agreeing are rarely all wrong (two are, often, on clutter).
constexpr int kAgreeingToForgiveAMiss = 3;

// Step 3 for one camera: per pixel the median of the samples its covers leave free (`background`
// holds the median of all samples, which stands where no sample covers the pixel).
void uncoveredMedian(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& covers,
                     cv::Mat& background, cv::Mat& undecided) {
  const int n = static_cast<int>(images.size());
  undecided = cv::Mat::zeros(background.size(), CV_8UC1);
  std::vector<int> present;
  for (int k = 0; k < n; ++k)
    if (!images[k].empty()) present.push_back(k);
  parallelFor(background.rows, [&](int y) {
    std::vector<uchar> covered(n);
    std::vector<uchar> values[3];
    for (int x = 0; x < background.cols; ++x) {
      int count_covered = 0;
      for (int k : present) {
        covered[k] = covers[k].at<uchar>(y, x) ? 1 : 0;
        count_covered += covered[k];
      }
      if (count_covered == 0) continue;  // the median stands: no sample puts the subject here
      if (count_covered == static_cast<int>(present.size())) {
        undecided.at<uchar>(y, x) = 255;
        continue;
      }
      // The background is the median of the samples that leave the pixel free.
      for (auto& v : values) v.clear();
      for (int k : present) {
        if (covered[k]) continue;
        const cv::Vec3b& p = images[k].at<cv::Vec3b>(y, x);
        for (int ch = 0; ch < 3; ++ch) values[ch].push_back(p[ch]);
      }
      cv::Vec3b& out = background.at<cv::Vec3b>(y, x);
      for (int ch = 0; ch < 3; ++ch) {
        auto mid = values[ch].begin() + values[ch].size() / 2;
        std::nth_element(values[ch].begin(), mid, values[ch].end());
        out[ch] = *mid;
      }
    }
  });
}

}  // namespace

std::vector<cv::Mat> hullCover(const Rig& rig, const Box3d& volume,
                               const std::vector<cv::Mat>& masks, double cell_size) {
  const int n = static_cast<int>(rig.cameras.size());
  // Each mask grown by half a cell's projection, so that a cell whose centre falls just outside a
  // thin limb's silhouette still counts as seen there: the coarse hull contains the fine one.
  std::vector<cv::Mat> grown(n);
  std::vector<double> ppm(n);
  for (int c = 0; c < n; ++c) {
    ppm[c] = pixelsPerMetre(rig.cameras[c], volume);
    if (masks[c].empty()) continue;
    const int r = std::max(1, static_cast<int>(std::ceil(0.5 * cell_size * ppm[c])));
    cv::dilate(masks[c], grown[c],
               cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  }
  const Eigen::Vector3i cells =
      ((volume.max - volume.min) / cell_size).array().ceil().cast<int>().max(1);
  std::vector<Eigen::Vector3d> kept;
  for (int iz = 0; iz < cells.z(); ++iz)
    for (int iy = 0; iy < cells.y(); ++iy)
      for (int ix = 0; ix < cells.x(); ++ix) {
        const Eigen::Vector3d x =
            volume.min + cell_size * Eigen::Vector3d(ix + 0.5, iy + 0.5, iz + 0.5);
        // A cell out of a view's image counts against it: where fewer views look, clutter
        // that two of them happen to share would pass.
        int views = 0, against = 0;
        for (int c = 0; c < n && against <= 1; ++c) {
          if (grown[c].empty()) continue;
          ++views;
          const auto p = rig.cameras[c].project(x);
          against += !p || !rig.cameras[c].inImage(*p) ||
                     grown[c].at<uchar>(Camera::pixelOf(*p).y(), Camera::pixelOf(*p).x()) == 0;
        }
        const int agreeing = views - against;
        if ((against == 0 && agreeing >= 2) ||
            (against == 1 && agreeing >= kAgreeingToForgiveAMiss))
          kept.push_back(x);
      }
  std::vector<cv::Mat> covers(n);
  for (int c = 0; c < n; ++c) {
    const Camera& cam = rig.cameras[c];
    covers[c] = cv::Mat::zeros(cam.height, cam.width, CV_8UC1);
    std::vector<cv::Point> pts;
    for (const Eigen::Vector3d& x : kept)
      if (const auto p = cam.project(x))
        pts.emplace_back(static_cast<int>(std::lround(p->x())),
                         static_cast<int>(std::lround(p->y())));
    if (pts.size() < 3) continue;
    std::vector<cv::Point> hull;
    cv::convexHull(pts, hull);
    cv::fillConvexPoly(covers[c], hull, cv::Scalar(255));
    // The cells' own extent around their centres.
    const int r = std::max(1, static_cast<int>(std::lround(0.5 * cell_size * ppm[c])));
    cv::dilate(covers[c], covers[c],
               cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  }
  return covers;
}

std::vector<EstimatedBackground> estimateBackgrounds(
    const Rig& rig, const Box3d& volume, const std::vector<std::vector<cv::Mat>>& samples,
    const ExtractorOptions& extract, double cell_size) {
  const int n = static_cast<int>(rig.cameras.size());
  if (static_cast<int>(samples.size()) != n)
    throw Error("background estimate: samples for " + std::to_string(samples.size()) +
                " cameras, the rig has " + std::to_string(n));
  const int count = n ? static_cast<int>(samples[0].size()) : 0;
  std::vector<EstimatedBackground> out(n);
  for (int c = 0; c < n; ++c) {
    std::vector<cv::Mat> present;
    for (const cv::Mat& m : samples[c])
      if (!m.empty()) present.push_back(m);
    if (present.empty())
      throw Error("background estimate: camera " + rig.cameras[c].name + " has no frames");
    out[c].image = medianBackground(present);
  }
  // The masks of step 1 keep every component: the volume, not a component's size, tells the
  // subject from the people around.
  CleanupOptions cleanup = extract.cleanup;
  cleanup.max_components = 0;
  std::vector<std::vector<cv::Mat>> covers(n, std::vector<cv::Mat>(count));
  parallelFor(count, [&](int k) {
    std::vector<cv::Mat> masks(n), shadows(n);
    for (int c = 0; c < n; ++c) {
      if (samples[c][k].empty()) continue;
      const cv::Mat raw =
          subtractBackground(samples[c][k], out[c].image, extract.foreground, &shadows[c]);
      masks[c] = cleanMask(raw, cleanup);
    }
    std::vector<cv::Mat> cover = hullCover(rig, volume, masks, cell_size);
    // A frame that casts the subject's shadow on a pixel does not show its background either.
    for (int c = 0; c < n; ++c)
      if (!samples[c][k].empty())
        covers[c][k] = shadows[c].empty() ? cover[c] : (cover[c] | shadows[c]);
  });
  for (int c = 0; c < n; ++c) {
    uncoveredMedian(samples[c], covers[c], out[c].image, out[c].undecided);
    out[c].undecided_fraction =
        static_cast<double>(cv::countNonZero(out[c].undecided)) / out[c].undecided.total();
  }
  return out;
}

}  // namespace voxcap

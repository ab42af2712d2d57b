#include "voxcap/calib/intrinsics.h"

#include <algorithm>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "voxcap/core/error.h"

namespace voxcap {

cv::Matx33d opencvK(const Camera& cam) {
  return {cam.K(0, 0), cam.K(0, 1), cam.K(0, 2), 0, cam.K(1, 1), cam.K(1, 2), 0, 0, 1};
}

Eigen::Matrix3d voxcapK(const cv::Matx33d& K) {
  Eigen::Matrix3d out;
  out << K(0, 0), K(0, 1), K(0, 2), 0, K(1, 1), K(1, 2), 0, 0, 1;
  return out;
}

namespace {

struct Calibration {
  cv::Matx33d K;
  cv::Mat dist;
  std::vector<double> view_rms;
  double rms = 0;
};

Calibration calibrate(cv::Size size, const std::vector<const BoardView*>& views,
                      const BoardSpec& spec, bool fix_k3) {
  const std::vector<cv::Point3f> all = spec.objectPoints();
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (const BoardView* v : views) {
    object.emplace_back();
    image.emplace_back();
    for (std::size_t i = 0; i < v->corners.size(); ++i)
      if (cornerSeen(v->corners[i]))
        object.back().push_back(all[i]), image.back().push_back(v->corners[i]);
  }
  Calibration c;
  c.K = cv::Matx33d::eye();
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat std_in, std_ext, per_view;
  c.rms = cv::calibrateCamera(
      object, image, size, c.K, c.dist, rvecs, tvecs, std_in, std_ext, per_view,
      fix_k3 ? cv::CALIB_FIX_K3 : 0,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
  for (int i = 0; i < per_view.rows; ++i) c.view_rms.push_back(per_view.at<double>(i));
  return c;
}

}  // namespace

IntrinsicsResult calibrateFromViews(const std::string& name, cv::Size size,
                                    const std::vector<BoardView>& views, const BoardSpec& spec,
                                    const IntrinsicsOptions& o) {
  IntrinsicsResult r;
  std::vector<const BoardView*> usable;
  for (const BoardView& v : views) {
    if (v.corners.empty())
      r.not_found.push_back(v.name);
    else
      usable.push_back(&v);
  }
  if (static_cast<int>(usable.size()) < o.min_views) {
    std::string msg = "camera " + name + ": the board (" + spec.text() + ") was found in " +
                      std::to_string(usable.size()) + " of " + std::to_string(views.size()) +
                      " images; at least " + std::to_string(o.min_views) + " are needed";
    if (!r.not_found.empty()) {
      msg += ". Not found in:";
      for (std::size_t i = 0; i < std::min<std::size_t>(r.not_found.size(), 8); ++i)
        msg += " " + r.not_found[i];
      if (r.not_found.size() > 8)
        msg += " (and " + std::to_string(r.not_found.size() - 8) + " more)";
    }
    throw Error(msg);
  }
  Calibration c = calibrate(size, usable, spec, o.fix_k3);
  // Reject outlier views (motion blur, a wrong detection) and calibrate again, twice at most.
  for (int round = 0; round < 2; ++round) {
    std::vector<double> sorted = c.view_rms;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2];
    std::vector<const BoardView*> kept;
    for (std::size_t i = 0; i < usable.size(); ++i) {
      if (c.view_rms[i] > o.max_view_error_px && c.view_rms[i] > o.max_view_error_ratio * median)
        r.rejected.push_back({usable[i]->name, c.view_rms[i]});
      else
        kept.push_back(usable[i]);
    }
    if (kept.size() == usable.size() || static_cast<int>(kept.size()) < o.min_views) break;
    usable = kept;
    c = calibrate(size, usable, spec, o.fix_k3);
  }
  for (std::size_t i = 0; i < usable.size(); ++i)
    r.views.push_back({usable[i]->name, c.view_rms[i]});
  r.rms_px = c.rms;
  r.camera.name = name;
  r.camera.width = size.width;
  r.camera.height = size.height;
  r.camera.K = voxcapK(c.K);
  for (int i = 0; i < 5 && i < static_cast<int>(c.dist.total()); ++i)
    r.camera.dist[i] = c.dist.at<double>(i);

  if (static_cast<int>(usable.size()) < o.recommended_views)
    r.warnings.push_back("only " + std::to_string(usable.size()) + " usable views; " +
                         std::to_string(o.recommended_views) +
                         " or more, with the board tilted and in every part of the image, give a "
                         "steadier calibration");
  if (spec.symmetric())
    r.warnings.push_back("the board (" + spec.text() +
                         ") is symmetric: it looks the same turned by 180 degrees, so its "
                         "corners may come in either order; fine for intrinsics, unreliable for "
                         "chaining cameras. Use a board "
                         "with one even and one odd count of inner corners (e.g. 9x6)");
  // Coverage: the corners of all views should reach the image's edges.
  float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
  for (const BoardView* v : usable)
    for (const cv::Point2f& p : v->corners)
      if (cornerSeen(p))
        x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x),
        y1 = std::max(y1, p.y);
  const double covered = (x1 - x0) * (y1 - y0) / (static_cast<double>(size.width) * size.height);
  if (covered < 0.5)
    r.warnings.push_back("the board's corners cover only " +
                         std::to_string(static_cast<int>(covered * 100)) +
                         "% of the image; show it near the edges and corners too, or the lens "
                         "distortion is guessed there");
  if (r.rms_px > 1.0)
    r.warnings.push_back("RMS reprojection error " + std::to_string(r.rms_px) +
                         " px is high (under 0.5 px is usual): check the board is flat and the "
                         "pattern size is right");
  return r;
}

IntrinsicsResult calibrateIntrinsics(const std::string& name,
                                     const std::vector<std::string>& images, const BoardSpec& spec,
                                     const IntrinsicsOptions& o) {
  if (images.empty()) throw Error("camera " + name + ": no calibration images");
  std::vector<BoardView> views;
  cv::Size size;
  cv::Mat first_unfound;
  for (const std::string& path : images) {
    const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (img.empty()) throw fileError(path, "unreadable or corrupt image");
    if (size.area() == 0) size = img.size();
    if (img.size() != size)
      throw fileError(path, "is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                                " but the first image of camera " + name + " is " +
                                std::to_string(size.width) + "x" + std::to_string(size.height));
    views.push_back({path, findBoardCorners(img, spec)});
    if (views.back().corners.empty() && first_unfound.empty()) first_unfound = img;
  }
  try {
    return calibrateFromViews(name, size, views, spec, o);
  } catch (const Error& e) {
    std::string msg = e.what();
    const std::vector<std::string> other = first_unfound.empty()
                                               ? std::vector<std::string>{}
                                               : patternsFoundInstead(first_unfound, spec);
    if (!other.empty()) {
      msg += ". A board of " + other[0] +
             " inner corners is found there: is --pattern right? (count the inner corners, "
             "where four squares meet, not the squares)";
    } else {
      msg +=
          ". Check --pattern (inner corners, columns x rows), that the whole board is in view, and "
          "the lighting";
    }
    throw Error(msg);
  }
}

std::string IntrinsicsResult::report() const {
  std::ostringstream out;
  char buf[256];
  std::snprintf(
      buf, sizeof(buf),
      "camera %s: %zu views, RMS reprojection error %.3f px; fx %.2f fy %.2f cx %.2f cy %.2f\n",
      camera.name.c_str(), views.size(), rms_px, camera.K(0, 0), camera.K(1, 1), camera.K(0, 2),
      camera.K(1, 2));
  out << buf;
  std::snprintf(buf, sizeof(buf), "  distortion k1 %.5f k2 %.5f p1 %.5f p2 %.5f k3 %.5f\n",
                camera.dist[0], camera.dist[1], camera.dist[2], camera.dist[3], camera.dist[4]);
  out << buf;
  for (const ViewError& v : views) {
    std::snprintf(buf, sizeof(buf), "  %-50s %.3f px\n", v.name.c_str(), v.rms_px);
    out << buf;
  }
  for (const ViewError& v : rejected) {
    std::snprintf(buf, sizeof(buf), "  rejected %-41s %.3f px (an outlier)\n", v.name.c_str(),
                  v.rms_px);
    out << buf;
  }
  if (!not_found.empty()) {
    out << "  board not found in " << not_found.size() << " image(s):";
    for (const std::string& n : not_found) out << " " << n;
    out << "\n";
  }
  for (const std::string& w : warnings) out << "  warning: " << w << "\n";
  return out.str();
}

}  // namespace voxcap

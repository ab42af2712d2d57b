#include "voxcap/init/initializer.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "voxcap/carving/carver.h"
#include "voxcap/carving/components.h"
#include "voxcap/io/cloud_io.h"
#include "voxcap/io/dataset.h"
#include "voxcap/pipeline/dump_writer.h"

namespace fs = std::filesystem;

namespace voxcap {
namespace {

// The shins must lie this far apart across the facing (a fraction of the height: 2 cm at 1.75 m)
// for their sides to be told.
constexpr double kMinShinsAcross = 0.012;
// Step 5: a view whose 2D skeleton spreads at least this fraction of the chosen view's votes too.
constexpr double kVotingSpread = 0.6;

}  // namespace

cv::Mat mirrorLabels(const cv::Mat& labels, LimbSides which) {
  cv::Mat out = labels.clone();
  for (int y = 0; y < out.rows; ++y) {
    uchar* row = out.ptr<uchar>(y);
    for (int x = 0; x < out.cols; ++x)
      if (row[x] <= kNumParts)
        row[x] = static_cast<uchar>(idx(mirrorPart(static_cast<BodyPart>(row[x]), which)));
  }
  return out;
}

Initializer::Initializer(const Rig& rig, const InitOptions& options, const std::string& cache_dir)
    : rig_(rig), options_(options) {
  table_ = std::make_shared<LookupTable>(LookupTable::loadOrBuild(rig, options.grid, cache_dir));
}

void Initializer::carveSubject(const std::vector<cv::Mat>& masks,
                               const std::vector<cv::Mat>& labels, LabelledCloud& voxels) const {
  Carver(*table_).carve(masks, labels, 0, voxels);
  voxels = largestComponent(voxels, options_.grid);
}

std::vector<cv::Mat> Initializer::sideMatchedLabels(const InitResult& r,
                                                    const LabelledCloud& voxels) const {
  const int nc = static_cast<int>(rig_.cameras.size());
  std::vector<cv::Mat> labels(nc);
  labels[r.view] = r.labels;  // as it is, unless matched below
  if (!options_.multi_view) return labels;
  // The 3D centroids of the subject's left and right arm (thigh, shin).
  struct Pair {
    Eigen::Vector3d left = Eigen::Vector3d::Zero(), right = Eigen::Vector3d::Zero();
    int nl = 0, nr = 0;
  } arms, thighs, shins;
  for (const VoxelPoint& v : voxels) {
    const BodyPart part = static_cast<BodyPart>(v.label);
    const Eigen::Vector3d x(v.x, v.y, v.z);
    if (part == BodyPart::LUpperArm || part == BodyPart::LLowerArm) arms.left += x, ++arms.nl;
    if (part == BodyPart::RUpperArm || part == BodyPart::RLowerArm) arms.right += x, ++arms.nr;
    if (part == BodyPart::LUpperLeg) thighs.left += x, ++thighs.nl;
    if (part == BodyPart::RUpperLeg) thighs.right += x, ++thighs.nr;
    if (part == BodyPart::LLowerLeg) shins.left += x, ++shins.nl;
    if (part == BodyPart::RLowerLeg) shins.right += x, ++shins.nr;
  }
  const double best = r.views[r.view].spread;
  for (int c = 0; c < nc; ++c) {
    const Skeleton2d& s = r.views[c];
    if (!s.ok || s.spread < kVotingSpread * best) continue;
    const Camera& cam = rig_.cameras[c];
    // Whether the left one of a pair projects on the +v2 side of the right one (side 0, which
    // Step 2 labels left).
    auto leftOnPlusV2 = [&](const Pair& p) -> std::optional<bool> {
      if (p.nl == 0 || p.nr == 0) return std::nullopt;
      const auto pl = cam.project(p.left / p.nl), pr = cam.project(p.right / p.nr);
      if (!pl || !pr) return std::nullopt;
      return (*pl - *pr).dot(s.v2) >= 0;
    };
    const auto a = leftOnPlusV2(arms), t = leftOnPlusV2(thighs), h = leftOnPlusV2(shins);
    if (!a || !t || !h) continue;
    const LimbSides swap{!*a, !*t, !*h};
    const cv::Mat view_labels =
        c == r.view ? r.labels : classifyPixels(s.silhouette, regionModel(s));
    labels[c] =
        swap.arms || swap.thighs || swap.shins ? mirrorLabels(view_labels, swap) : view_labels;
  }
  return labels;
}

InitResult Initializer::run(const SilhouetteSet& sil) const {
  InitResult r;
  const int nc = static_cast<int>(rig_.cameras.size());
  r.views.resize(nc);
  std::string why;
  for (int c = 0; c < nc; ++c) {
    if (c >= static_cast<int>(sil.masks.size()) || sil.masks[c].empty()) {
      r.views[c].reason = "no silhouette";
      continue;
    }
    r.views[c] = extractSkeleton2d(sil.masks[c], options_.skeleton2d);
    if (!r.views[c].ok)
      why += (why.empty() ? "" : "; ") + rig_.cameras[c].name + ": " + r.views[c].reason;
    else if (r.view < 0 || r.views[c].spread > r.views[r.view].spread)
      r.view = c;
  }
  if (r.view < 0) {
    r.reason = "no view gives a 2D skeleton (" + why + ")";
    return r;
  }
  const Skeleton2d& best = r.views[r.view];
  r.labels = classifyPixels(best.silhouette, regionModel(best));

  // Labelled carving: only the chosen view votes on labels.
  std::vector<cv::Mat> labels(nc);
  labels[r.view] = r.labels;
  r.voxels.reset(new LabelledCloud);
  carveSubject(sil.masks, labels, *r.voxels);
  if (r.voxels->size() < 200) {
    r.reason = "too few voxels carved (" + std::to_string(r.voxels->size()) + ")";
    return r;
  }
  // Height: the rig's, else the top of the head voxels (the floor is z = 0).
  double top = 0;
  for (const VoxelPoint& v : *r.voxels)
    if (v.label == static_cast<std::uint32_t>(idx(BodyPart::Head)))
      top = std::max(top, static_cast<double>(v.z));
  r.height = rig_.subject_height ? *rig_.subject_height : top + 0.5 * options_.grid.voxelSize();
  if (r.height < 1.0 || r.height > 2.4) {
    r.reason = "implausible subject height " + std::to_string(r.height) + " m";
    return r;
  }
  Eigen::Vector3d body = Eigen::Vector3d::Zero();
  for (const VoxelPoint& v : *r.voxels) body += Eigen::Vector3d(v.x, v.y, v.z);
  body /= static_cast<double>(r.voxels->size());
  // Without usable feet, assume the chosen view sees the subject's front.
  const std::optional<Eigen::Vector3d> facing =
      facingFromFeet(*r.voxels, r.height, rig_.cameras[r.view].centre() - body);
  if (!facing) {
    r.reason = "the feet point opposite ways: the facing, and so left from right, is not known";
    return r;
  }
  SideVotes sides;
  resolveSides(*r.voxels, *facing, &sides);
  // Left from right by the shins needs them apart across the facing: in a stride with the feet in
  // line a few degrees of facing decide it.
  if (const double across = sides.shins; across < kMinShinsAcross * r.height) {
    r.reason = "the shins lie in line (" +
               std::to_string(static_cast<int>(std::lround(100 * across))) +
               " cm apart across the facing): which is left is not known";
    return r;
  }

  // With the sides known in 3D, the other well-spread views vote too.
  labels = sideMatchedLabels(r, *r.voxels);
  if (std::count_if(labels.begin(), labels.end(), [](const cv::Mat& m) { return !m.empty(); }) >
      1) {
    carveSubject(sil.masks, labels, *r.voxels);
    r.labels = labels[r.view];  // resolveSides may have swapped the chosen view's sides too
  }
  const Pose3d p = poseFromLabelledVoxels(*r.voxels, options_.grid, r.height, options_.limits);
  if (!p.ok) {
    r.reason = "3D pose: " + p.reason;
    r.check = p.check;
    return r;
  }
  r.pose = p.pose;
  r.model = p.model;
  // The left-right axis for the body fit (sides.h): the feet's first, however far the junctions lie
  // from it (docs/method.md, "The body fit's left-right axis").
  r.across = bodyFitAcross(*r.voxels, options_.grid, r.height, r.pose);
  r.ok = true;
  return r;
}

void Initializer::dump(const InitResult& r, int frame, const std::string& dir) {
  fs::create_directories(dir);
  const std::string stem = (fs::path(dir) / frameFileName(frame, "")).string();
  if (r.view >= 0) {
    const Skeleton2d& s = r.views[r.view];
    cv::Mat dt8;
    s.dt.convertTo(dt8, CV_8U, 255.0 / std::max(1.0, s.dt_max));
    cv::imwrite(stem + "_dt.png", dt8);
    cv::imwrite(stem + "_torso.png", s.torso_mask);
    cv::imwrite(stem + "_regions.png", drawRegionOverlay(s, regionModel(s)));
    if (!r.labels.empty()) cv::imwrite(stem + "_labels.png", colouriseLabels(r.labels));
  }
  if (r.voxels && !r.voxels->empty()) savePcd(stem + "_labelled.pcd", *r.voxels);
}

}  // namespace voxcap

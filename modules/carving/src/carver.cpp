#include "voxcap/carving/carver.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "voxcap/core/error.h"

namespace voxcap {

int viewsRequired(int min_views, int cameras_present) {
  return min_views <= 0 ? cameras_present : std::min(min_views, cameras_present);
}

namespace {

// A mask's integral image over the box of its non-zero pixels only (the subject covers a small part
// of the frame; outside the box every sum is 0).
struct BoxIntegral {
  cv::Rect box;
  cv::Mat integral;  // (box.height + 1) x (box.width + 1), CV_32S
};

BoxIntegral boxIntegral(const cv::Mat& mask) {
  BoxIntegral out;
  out.box = cv::boundingRect(mask);
  if (!out.box.empty()) cv::integral(mask(out.box), out.integral, CV_32S);
  return out;
}

// Sum of mask values in [x0, x1) x [y0, y1), the rectangle clipped to the box.
inline std::int64_t rectSum(const BoxIntegral& b, const LookupTable::BlockRect& r) {
  if (b.box.empty()) return 0;
  const int x0 = std::clamp(r.x0 - b.box.x, 0, b.box.width),
            x1 = std::clamp(r.x1 - b.box.x, 0, b.box.width);
  const int y0 = std::clamp(r.y0 - b.box.y, 0, b.box.height),
            y1 = std::clamp(r.y1 - b.box.y, 0, b.box.height);
  const int* top = b.integral.ptr<int>(y0);
  const int* bottom = b.integral.ptr<int>(y1);
  return static_cast<std::int64_t>(bottom[x1]) - bottom[x0] - top[x1] + top[x0];
}

int voteLabel(const std::array<int, 256>& votes, const std::vector<int>& seen) {
  int best = 0, best_votes = 0;
  for (int l : seen)
    if (votes[l] > best_votes || (votes[l] == best_votes && l < best))
      best = l, best_votes = votes[l];
  return best;
}

}  // namespace

void Carver::carve(const std::vector<cv::Mat>& masks, const std::vector<cv::Mat>& labels,
                   int min_views, LabelledCloud& out, CarveStats* stats) const {
  const VoxelGrid& grid = table_.grid();
  const int nc = table_.cameraCount();
  if (static_cast<int>(masks.size()) != nc)
    throw Error("carving got " + std::to_string(masks.size()) + " masks for a rig of " +
                std::to_string(nc) + " cameras");
  std::vector<int> cams;
  std::vector<BoxIntegral> integrals(nc);
  for (int c = 0; c < nc; ++c) {
    if (masks[c].empty()) continue;
    if (masks[c].type() != CV_8UC1 || masks[c].cols != table_.imageWidth(c) ||
        !masks[c].isContinuous())
      throw Error("carving: mask of camera " + std::to_string(c) +
                  " is not a continuous 8-bit image of the rig's size");
    cams.push_back(c);
    integrals[c] = boxIntegral(masks[c]);
  }
  const bool labelled = !labels.empty();
  const int present = static_cast<int>(cams.size());
  const int required = viewsRequired(min_views, present);
  CarveStats st;
  st.cameras_used = present;
  st.views_required = required;
  out.clear();
  if (present == 0 || required == 0) {
    if (stats) *stats = st;
    return;
  }

  constexpr int kV = LookupTable::kVoxelsPerBlock;
  std::vector<int> maybe, full, rest;
  std::array<int, 256> votes{};
  std::vector<int> seen;
  auto emit = [&](int b, int v) {
    int i, j, k;
    grid.voxelOfBlock(b, v, i, j, k);
    const Eigen::Vector3d p = grid.centre(i, j, k);
    VoxelPoint vp(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    if (labelled) {
      seen.clear();
      for (int c : cams) {
        if (labels[c].empty()) continue;
        const int px = table_.pixel(c, b, v);
        if (px < 0 || !masks[c].data[px]) continue;
        const int l = labels[c].data[px];
        if (l == 0) continue;
        if (votes[l]++ == 0) seen.push_back(l);
      }
      vp.label = static_cast<std::uint32_t>(voteLabel(votes, seen));
      for (int l : seen) votes[l] = 0;
    }
    out.push_back(vp);
  };

  for (int b = 0; b < grid.blockCount(); ++b) {
    maybe.clear();
    full.clear();
    for (int c : cams) {
      const LookupTable::BlockRect& r = table_.rect(c, b);
      if (r.flags & LookupTable::kNoneInImage) continue;
      const std::int64_t s = rectSum(integrals[c], r);
      if (s == 0) continue;
      maybe.push_back(c);
      const std::int64_t area = static_cast<std::int64_t>(r.x1 - r.x0) * (r.y1 - r.y0);
      if ((r.flags & LookupTable::kAllInImage) && s == 255 * area) full.push_back(c);
    }
    if (static_cast<int>(maybe.size()) < required) {
      ++st.blocks_empty;
      continue;
    }
    if (static_cast<int>(full.size()) >= required) {
      ++st.blocks_full;
      for (int v = 0; v < kV; ++v) emit(b, v);
      continue;
    }
    ++st.blocks_refined;
    // Cameras where the whole block is foreground count for every voxel without a look-up; the
    // others are asked voxel by voxel until the vote is decided either way.
    rest.clear();
    for (int c : maybe)
      if (std::find(full.begin(), full.end(), c) == full.end()) rest.push_back(c);
    const int given = static_cast<int>(full.size());
    for (int v = 0; v < kV; ++v) {
      int agree = given, left = static_cast<int>(rest.size());
      for (int c : rest) {
        if (agree >= required || agree + left < required) break;
        --left;
        const int px = table_.pixel(c, b, v);
        if (px >= 0 && masks[c].data[px]) ++agree;
      }
      if (agree >= required) emit(b, v);
    }
  }
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  out.is_dense = true;
  if (stats) *stats = st;
}

void carveNaive(const Rig& rig, const VoxelGrid& grid, const std::vector<cv::Mat>& masks,
                int min_views, LabelledCloud& out) {
  out.clear();
  int present = 0;
  for (const cv::Mat& m : masks) present += !m.empty();
  const int required = viewsRequired(min_views, present);
  if (required == 0) return;
  for (int k = 0; k < grid.nz(); ++k)
    for (int j = 0; j < grid.ny(); ++j)
      for (int i = 0; i < grid.nx(); ++i) {
        const Eigen::Vector3d p = grid.centre(i, j, k);
        int agree = 0;
        for (size_t c = 0; c < rig.cameras.size(); ++c) {
          if (masks[c].empty()) continue;
          const auto px = rig.cameras[c].project(p);
          if (!px || !rig.cameras[c].inImage(*px)) continue;
          const Eigen::Vector2i pix = Camera::pixelOf(*px);
          if (masks[c].at<uchar>(pix.y(), pix.x())) ++agree;
        }
        if (agree >= required)
          out.push_back(VoxelPoint(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                   static_cast<float>(p.z())));
      }
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
}

}  // namespace voxcap

#include "voxcap/report/hull_recorder.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace voxcap {
namespace {

// Base64 of 3 int16 per point: 8 characters.
constexpr std::size_t kBytesPerPoint = 8;

std::uint64_t blockKey(const Eigen::Vector3i& cell, int d) {
  auto part = [d](int c) {
    return static_cast<std::uint64_t>(
               static_cast<std::uint32_t>(c >= 0 ? c / d : (c - d + 1) / d)) &
           0x1FFFFF;
  };
  return part(cell.x()) | part(cell.y()) << 21 | part(cell.z()) << 42;
}

}  // namespace

FrameHull thinHull(int frame, const CloudPayload& cloud, std::size_t max_points) {
  FrameHull hull;
  hull.frame = frame;
  if (!cloud.cloud || cloud.cloud->empty()) return hull;
  const bool classified = std::any_of(cloud.cloud->begin(), cloud.cloud->end(), [](const auto& p) {
    return p.voxel_class == static_cast<std::uint8_t>(VoxelClass::Surface);
  });
  std::vector<const VoxelPoint*> kept;
  for (const VoxelPoint& p : *cloud.cloud)
    if (!classified || p.voxel_class == static_cast<std::uint8_t>(VoxelClass::Surface))
      kept.push_back(&p);
  // A surface's voxel count falls about as 1/d^2 with the block edge d: start at the d that
  // would fit, and go coarser only if the surface folds more than that.
  int d = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(kept.size()) /
                                                           std::max<std::size_t>(1, max_points)))));
  for (;; ++d) {
    std::unordered_set<std::uint64_t> taken;
    taken.reserve(std::min(kept.size(), 2 * max_points));
    hull.points.clear();
    for (const VoxelPoint* p : kept)
      if (taken.insert(blockKey(cloud.grid.cellOf(*p), d)).second)
        hull.points.emplace_back(p->x, p->y, p->z);
    if (hull.points.size() <= max_points) break;
  }
  hull.point_size = cloud.voxelSize() * d;
  return hull;
}

HullRecorder::HullRecorder(int frames_expected, HullRecorderOptions options) : options_(options) {
  const std::size_t per_hull = std::max<std::size_t>(1, options_.max_points * kBytesPerPoint);
  const std::size_t fit = std::max<std::size_t>(1, options_.budget_bytes / per_hull);
  every_ =
      static_cast<int>(std::max<std::size_t>(1, (std::max(frames_expected, 1) + fit - 1) / fit));
}

void HullRecorder::observe(int frame, const FrameContext& context) {
  const int index = seen_++;
  if (index % every_ != 0 || !context.has(PayloadType::Cloud)) return;
  FrameHull hull = thinHull(frame, context.cloud(), options_.max_points);
  if (!hull.points.empty()) hulls_.push_back(std::move(hull));
}

std::function<void(int, const FrameContext&)> HullRecorder::observer() {
  return [this](int frame, const FrameContext& context) { observe(frame, context); };
}

}  // namespace voxcap

#include "voxcap/core/voxel_grid.h"

#include <cmath>
#include <cstdio>

#include "voxcap/core/error.h"

namespace voxcap {
namespace {

// The grid's cells along each axis over `volume`, rounded up to whole blocks; counted in double,
// so that no size overflows before requireGridFits has looked at it.
Eigen::Vector3d cellsPerAxis(const Box3d& volume, double cell) {
  Eigen::Vector3d n;
  for (int a = 0; a < 3; ++a)
    n[a] = std::max(1.0, std::ceil(std::ceil((volume.max[a] - volume.min[a]) / cell - 1e-9) /
                                   VoxelGrid::kBlock)) *
           VoxelGrid::kBlock;
  return n;
}

}  // namespace

VoxelGrid::VoxelGrid(const Box3d& volume, double voxel_size)
    : origin_(volume.min), voxel_size_(voxel_size) {
  if (!(voxel_size > 0)) throw Error("voxel size must be > 0");
  requireGridFits(volume, voxel_size, GridLimit{}, "the voxel size");
  const Eigen::Vector3d n = cellsPerAxis(volume, voxel_size);
  for (int a = 0; a < 3; ++a) n_[a] = static_cast<int>(n[a]);
}

VoxelGrid VoxelGrid::around(const std::vector<Eigen::Vector3f>& centres, double voxel_size) {
  if (!(voxel_size > 0)) throw Error("voxel size must be > 0");
  if (centres.empty())
    return VoxelGrid(Box3d{Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(voxel_size)},
                     voxel_size);
  const Eigen::Vector3d first = centres[0].cast<double>();
  Eigen::Vector3i lo = Eigen::Vector3i::Zero(), hi = lo;
  for (const Eigen::Vector3f& p : centres) {
    const Eigen::Vector3d q = (p.cast<double>() - first) / voxel_size;
    const Eigen::Vector3i c(static_cast<int>(std::lround(q.x())),
                            static_cast<int>(std::lround(q.y())),
                            static_cast<int>(std::lround(q.z())));
    lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  }
  Box3d box;
  box.min = first + (lo.cast<double>() - Eigen::Vector3d::Constant(0.5)) * voxel_size;
  box.max = first + (hi.cast<double>() + Eigen::Vector3d::Constant(0.5)) * voxel_size;
  return VoxelGrid(box, voxel_size);
}

VoxelGrid VoxelGrid::around(const LabelledCloud& cloud, double voxel_size) {
  std::vector<Eigen::Vector3f> centres;
  centres.reserve(cloud.size());
  for (const VoxelPoint& p : cloud) centres.push_back(p.getVector3fMap());
  return around(centres, voxel_size);
}

Eigen::Vector3i VoxelGrid::cellOfPoint(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return Eigen::Vector3i::Constant(-1000000000);
  const Eigen::Vector3d q = ((p - origin_) / voxel_size_).array().floor();
  // Clamped so that a point far outside gives a cell outside, never an overflow.
  const Eigen::Vector3d c = q.cwiseMax(-1e9).cwiseMin(1e9);
  return Eigen::Vector3i(static_cast<int>(c.x()), static_cast<int>(c.y()), static_cast<int>(c.z()));
}

void VoxelGrid::voxelOfBlock(int b, int v, int& i, int& j, int& k) const {
  const int bx = b % blocksX();
  const int by = (b / blocksX()) % blocksY();
  const int bz = b / (blocksX() * blocksY());
  i = bx * kBlock + v % kBlock;
  j = by * kBlock + (v / kBlock) % kBlock;
  k = bz * kBlock + v / (kBlock * kBlock);
}

namespace {

std::string bytesText(double bytes) {
  const char* units[] = {"bytes", "kB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (bytes >= 1000 && u < 5) bytes /= 1000, ++u;
  char buf[48];
  std::snprintf(buf, sizeof(buf), u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return buf;
}

}  // namespace

void requireGridFits(const Box3d& volume, double cell, const GridLimit& limit,
                     const std::string& cell_option) {
  const Eigen::Vector3d extent = volume.max - volume.min;
  const Eigen::Vector3d n = cellsPerAxis(volume, cell);
  const double cells = n.prod(), bytes = cells * limit.bytes_per_cell;
  const bool too_many = cells > limit.max_cells;
  const bool too_big = limit.bytes_per_cell > 0 && bytes > limit.max_bytes;
  if (!too_many && !too_big) return;
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "the capture volume, %.2f x %.2f x %.2f m, at %g m cells (%s) makes a grid of "
                "%.0f x %.0f x %.0f = %.3g cells",
                extent.x(), extent.y(), extent.z(), cell, cell_option.c_str(), n.x(), n.y(), n.z(),
                cells);
  std::string text = buf;
  if (too_big)
    text += ", about " + bytesText(bytes) + ", over the " + bytesText(limit.max_bytes) + " allowed";
  if (too_many) {
    std::snprintf(buf, sizeof(buf), ", over the %.3g cells allowed", limit.max_cells);
    text += buf;
  }
  throw Error(text + ": shrink the rig's `volume` (rig.yaml) or raise " + cell_option);
}

Box3d captureVolume(const Rig& rig) {
  if (rig.volume) return *rig.volume;
  if (rig.cameras.empty()) throw Error("rig has no cameras: no capture volume");
  // Search the floor area around the cameras at 5 cm for points every camera sees.
  double reach = 1.0;
  for (const Camera& cam : rig.cameras) reach = std::max(reach, cam.centre().head<2>().norm());
  const double step = 0.05;
  Box3d box;
  box.min = Eigen::Vector3d::Constant(1e9);
  box.max = Eigen::Vector3d::Constant(-1e9);
  bool any = false;
  for (double z = 0.0; z <= 2.5 + 1e-9; z += step)
    for (double y = -reach; y <= reach; y += step)
      for (double x = -reach; x <= reach; x += step) {
        const Eigen::Vector3d p(x, y, z);
        bool all = true;
        for (const Camera& cam : rig.cameras) {
          const auto px = cam.project(p);
          if (!px || !cam.inImage(*px)) {
            all = false;
            break;
          }
        }
        if (!all) continue;
        any = true;
        box.min = box.min.cwiseMin(p);
        box.max = box.max.cwiseMax(p);
      }
  if (!any)
    throw Error("no point of the floor area is seen by every camera; give rig.yaml a 'volume'");
  box.min -= Eigen::Vector3d(step, step, 0);
  box.max += Eigen::Vector3d(step, step, 0);
  box.min.z() = std::max(0.0, box.min.z());
  box.max.z() = std::min(2.5, box.max.z());
  return box;
}

}  // namespace voxcap

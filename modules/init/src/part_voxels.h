#pragma once
// The labelled voxels of each body part, and their centroid: shared by the side resolution
// (sides.cpp) and the initial pose (pose3d.cpp). Private to the init module.

#include <Eigen/Core>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/voxel_point.h"

namespace voxcap::init_detail {

struct PartVoxels {
  std::vector<Eigen::Vector3d> points[kNumParts + 1];
  explicit PartVoxels(const LabelledCloud& c) {
    for (const VoxelPoint& v : c)
      if (v.label <= static_cast<std::uint32_t>(kNumParts))
        points[v.label].emplace_back(v.x, v.y, v.z);
  }
  const std::vector<Eigen::Vector3d>& of(BodyPart p) const { return points[idx(p)]; }
};

inline Eigen::Vector3d centroid(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const auto& p : pts) s += p;
  return pts.empty() ? s : Eigen::Vector3d(s / pts.size());
}

}  // namespace voxcap::init_detail

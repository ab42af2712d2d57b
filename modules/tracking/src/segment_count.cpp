#include "voxcap/tracking/segment_count.h"

namespace voxcap {
namespace {

// AVX2 where the processor has it (function multiversioning); the same operations either way.
__attribute__((target_clones("avx2", "default"))) int countInsideOf(const float* x, const float* y,
                                                                    const float* z,
                                                                    const float* squared, int n,
                                                                    float dx, float dy, float dz,
                                                                    float lo, float hi, float r2) {
  int count = 0;
  for (int i = 0; i < n; ++i) {
    const float t = x[i] * dx + y[i] * dy + z[i] * dz;
    count += (t >= lo) & (t <= hi) & (squared[i] - t * t <= r2);
  }
  return count;
}

}  // namespace

PivotVoxels::PivotVoxels(const std::vector<Eigen::Vector3f>& voxels, const Eigen::Vector3f& pivot,
                         float reach) {
  const float reach2 = reach * reach;
  for (const auto& v : voxels) {
    const Eigen::Vector3f q = v - pivot;
    const float squared = q.squaredNorm();
    if (reach > 0 && squared > reach2) continue;
    x_.push_back(q.x()), y_.push_back(q.y()), z_.push_back(q.z()), squared_.push_back(squared);
  }
}

int PivotVoxels::countInside(const Eigen::Vector3f& dir, float lo, float hi, float radius) const {
  return countInsideOf(x_.data(), y_.data(), z_.data(), squared_.data(),
                       static_cast<int>(x_.size()), dir.x(), dir.y(), dir.z(), lo, hi,
                       radius * radius);
}

}  // namespace voxcap

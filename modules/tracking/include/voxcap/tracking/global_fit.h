#pragma once
// Paper Sec. 4.3, Step 4, global optimisation:
//   f(R, T) = sum_i sum_j || (R P_i + T) - P'_j ||^2                              (Eq. 6)
// over the updated model's points P and the surface voxels P', each model point paired with its
// nearest surface voxel (pairs farther than a bound dropped), solved by SVD
// (pcl::registration::TransformationEstimationSVD) and iterated a few times; every joint then moves
// by P^t = R P^{t-1} + T. The fit is kept only if it lowers the mean residual.

#include <Eigen/Core>
#include <vector>

namespace voxcap {

struct GlobalFit {
  bool applied = false;
  Eigen::Matrix4f transform = Eigen::Matrix4f::Identity();
  double residual_before = 0.0, residual_after = 0.0;  // mean pair distance, metres
};

GlobalFit globalFit(const std::vector<Eigen::Vector3f>& model_points,
                    const std::vector<Eigen::Vector3f>& surface_voxels, double max_distance = 0.05,
                    int iterations = 3);

}  // namespace voxcap

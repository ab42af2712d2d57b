#pragma once
// Paper Sec. 4.3, Step 2: each voxel goes to the body part at the smallest Mahalanobis distance
//   d(v, m_i^t) = (v - u_i) k_i (v - u_i)^T                                  (Eq. 5)
// with u_i the mean and k_i the inverse covariance of the model points sampled from part i at the
// predicted pose (the paper calls k_i the covariance matrix; the Mahalanobis form needs its
// inverse). The covariance is regularised by a voxel's size so thin parts stay well conditioned.
// Voxels far from every part (d above `max_distance`, in squared standard deviations) stay
// unlabelled (0). A second method, `cylinder`, labels by the distance to each cylinder's surface,
// for comparison.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "voxcap/core/body_model.h"

namespace voxcap {

enum class LabelMethod { Mahalanobis, Cylinder };
LabelMethod parseLabelMethod(const std::string& name);

struct PartGaussian {
  Eigen::Vector3d mean;
  Eigen::Matrix3d inverse_covariance;
};

// u_i and k_i of every part (index = part id - 1) from model points.
std::vector<PartGaussian> partGaussians(const std::vector<ModelPoint>& model_points,
                                        double regulariser);

std::vector<std::uint8_t> labelVoxels(const std::vector<Eigen::Vector3f>& voxels,
                                      const BodyModel& model, const Skeleton& pose,
                                      LabelMethod method, double voxel_size,
                                      double max_distance = 16.0);

}  // namespace voxcap

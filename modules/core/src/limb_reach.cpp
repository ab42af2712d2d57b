#include "voxcap/core/limb_reach.h"

#include <algorithm>
#include <cmath>

namespace voxcap {

Eigen::Vector3d middleJoint(const Eigen::Vector3d& root, const Eigen::Vector3d& target,
                            double upper, double lower, const Eigen::Vector3d& bend) {
  const Eigen::Vector3d along = target - root;
  const double c = std::min(along.norm(), upper + lower - 1e-6);
  if (c < 1e-6) return root + upper * bend.normalized();
  const Eigen::Vector3d axis = along.normalized();
  const double x = (upper * upper - lower * lower + c * c) / (2 * c);
  Eigen::Vector3d out = bend - bend.dot(axis) * axis;
  if (out.norm() < 1e-9) out = axis.unitOrthogonal();
  return root + x * axis + std::sqrt(std::max(0.0, upper * upper - x * x)) * out.normalized();
}

void reachFor(Skeleton& pose, const LimbChain& chain, const Eigen::Vector3d& target,
              const Eigen::Vector3d& bend) {
  const double upper = pose.boneLength(chain.b), lower = pose.boneLength(chain.c);
  const Eigen::Vector3d root = pose[chain.a];
  const Eigen::Vector3d middle = middleJoint(root, target, upper, lower, bend);
  pose.set(chain.b, middle);
  pose.set(chain.c, middle + lower * (target - middle).normalized());
}

}  // namespace voxcap

#pragma once
// The project's own synthetic body (deliberately not the tracker's 10 cylinders): smooth rounded
// segments built from ellipsoids hung on the 15 joints: an ellipsoidal head, a tapered torso with
// shoulders and hips, tapered limbs, hands and feet. Proportions follow height and build.

#include <Eigen/Core>
#include <vector>

#include "voxcap/core/body_model.h"

namespace voxcap {

struct Ellipsoid {
  Eigen::Vector3d centre;
  Eigen::Matrix3d axes;   // columns: unit axes in world coordinates
  Eigen::Vector3d radii;  // metres, along the axes
  BodyPart part;
  bool contains(const Eigen::Vector3d& x) const;
};

struct BodyBuild {
  double height = 1.75;  // metres: scales every radius
  double girth = 1.0;    // 1 = average build; 1.2 heavier, 0.85 slimmer
};

// Parses "height=1.8,build=1.1" (either may be left out); throws voxcap::Error on anything else.
BodyBuild parseBodyBuild(const std::string& text);

std::vector<Ellipsoid> proceduralBody(const Skeleton& pose, const BodyBuild& build);

}  // namespace voxcap

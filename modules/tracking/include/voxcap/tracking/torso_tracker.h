#pragma once
// Paper Sec. 4.2, torso direction from a sampled direction set.
// Around the previous root, moved with the neck, N points spread uniformly over a disc of radius
// delta in the plane perpendicular to the previous torso axis; with the root itself they give N + 1
// candidate directions from the new neck. For each, the voxels whose projection falls inside the
// section [P_neck^t, P_root'^t(n)] and whose distance to it is below the torso radius are counted;
// the best direction gives P_root^t = P_neck^t + L_torso * direction. A second, finer round around
// the winner sharpens it (ours). The twist about the new axis (the torso's left direction, which
// the paper leaves to the limbs) comes from the cross-section of the shoulder band just below the
// neck (the shoulder girdle is far wider than deep): its widest direction, signed as before and
// limited in how far it may turn per frame.

#include <Eigen/Core>
#include <vector>

namespace voxcap {

struct TorsoOptions {
  double delta = 0.10;     // disc radius around the predicted root, metres
  int samples = 24;        // N
  double max_twist = 0.1;  // radians the torso may turn about its axis per frame
};

struct TorsoFit {
  bool ok = false;
  Eigen::Vector3d root, direction,
      left;  // direction: neck -> root (unit); left: unit, perpendicular
  int best_count = 0;
};

TorsoFit fitTorso(const std::vector<Eigen::Vector3f>& voxels, const Eigen::Vector3d& neck,
                  const Eigen::Vector3d& prev_neck, const Eigen::Vector3d& prev_root,
                  const Eigen::Vector3d& prev_left, double torso_length, double torso_radius,
                  const TorsoOptions& options = {});

// Points on a disc of radius `radius` in the plane perpendicular to `normal` (sunflower pattern).
std::vector<Eigen::Vector3d> discSamples(const Eigen::Vector3d& centre,
                                         const Eigen::Vector3d& normal, double radius, int n);

}  // namespace voxcap

#pragma once
// The body's extremities in a carved volume, in whatever pose it stands: geodesic extremities on
// the voxel graph (Plagemann et al., ICRA 2010, "AGEX"; Baak et al., ICCV 2011). Along the body
// from the torso's core, the head, hands and feet are the far ends: peaks of the geodesic
// distance. Each peak's path back to the core meets the trunk above the core (head, hands) or
// below it (feet, and the phantom limbs a visual hull from few cameras hangs between the legs).
// Below, the farthest are the feet; above, the thickest is the head and the two farthest the
// hands. Left from right is not decided here.

#include <optional>
#include <string>
#include <vector>

#include "voxcap/core/camera.h"
#include "voxcap/core/voxel_grid.h"

namespace voxcap {

enum class ExtremityKind { Head, Hand, Foot };

struct Extremity {
  ExtremityKind kind = ExtremityKind::Hand;
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();    // the voxel farthest along the body
  Eigen::Vector3d joint = Eigen::Vector3d::Zero();  // head centre, wrist or ankle (see below)
  double geodesic = 0.0;                            // from the core to the tip, metres
};

struct BodyDetection {
  bool ok = false;
  std::string reason;                              // why not, when !ok
  Eigen::Vector3d core = Eigen::Vector3d::Zero();  // the trunk voxel nearest the centroid
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();   // the torso's axis: from the core to the head
  // Head to foot along the body: the head's geodesic plus the feet's mean, a pose-free height.
  double length = 0.0;
  // Head first, then the hands (none, one or two: a hand against the body is part of it), then
  // the two feet.
  std::vector<Extremity> extremities;
  const Extremity* first(ExtremityKind kind) const;
};

struct ExtremityOptions {
  // Fewer voxels than this in the largest component is no body (at 2 cm a person is thousands).
  int min_voxels = 500;
  // The carved volume, if known: a body with a voxel in its outermost layer (sides or top) is cut
  // by it, not whole (a subject walking in), and is refused.
  Box3d volume;
  // Detect on voxels this many times the grid's size (each the union of the fine ones it holds):
  // 8 times fewer voxels at 2, for the per-frame seeds, where rough extremities suffice.
  int coarsen = 1;
};

// The extremities of the largest 26-connected component of `cloud` on `grid`.
BodyDetection detectExtremities(const LabelledCloud& cloud, const VoxelGrid& grid,
                                const ExtremityOptions& options = {});

}  // namespace voxcap

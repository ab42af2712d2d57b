#pragma once
// A motion: the 15 joints over time in voxcap's world (Z up, metres), at a fixed frame rate.
// From BVH: the four CMU naming schemes are mapped to the 15 joints, the file's Y-up axes turned to
// Z up (subject's left stays +X; facing +Z becomes facing -Y), lengths scaled to metres, a leading
// synthetic T-pose skipped, and the frames resampled to the output rate.

#include <string>
#include <vector>

#include "voxcap/core/skeleton.h"
#include "voxcap/motion/bvh.h"

namespace voxcap {

struct Motion {
  double fps = 60.0;
  std::vector<Skeleton> frames;
  int frameCount() const { return static_cast<int>(frames.size()); }
};

// The rotation taking a BVH file's Y-up axes to voxcap's Z-up world: (x, y, z) -> (x, -z, y).
Eigen::Matrix3d bvhAxesToWorld();

// Which naming scheme a BVH skeleton uses ("motionbuilder", "3dsmax", "daz", "asf"); throws
// voxcap::Error listing the joints it could not find.
std::string bvhNamingScheme(const BvhClip& clip);

struct BvhImportOptions {
  double fps = 60.0;           // output frame rate
  double metres_per_unit = 0;  // 0: guess from the skeleton's size
  int skip_tpose = -1;  // -1: drop the leadingRestFrames, 0: keep frame 0, 1: drop frame 0 only
};

// The 15 joints of one BVH frame in the file's own units and axes.
Skeleton bvhFrameJoints(const BvhClip& clip, int frame);
// The unit guessed for a clip: the CMU unit (0.0564444 m), cm, m, mm or inch, whichever makes the
// rest skeleton 1.3 - 2.2 m tall.
double guessMetresPerUnit(const BvhClip& clip);
bool isTPose(const Skeleton& file_joints);
// How many leading frames of a clip are not motion: a synthetic rest pose at frame 0 (a T-pose
// followed by motion, or any pose followed by a jump far larger than the clip's own steps) and the
// frames some exports spend blending out of it.
int leadingRestFrames(const BvhClip& clip);
Motion motionFromBvh(const BvhClip& clip, const BvhImportOptions& options = {});

// Linear resampling of joint positions to another frame rate.
Motion resample(const Motion& motion, double fps);

}  // namespace voxcap

#pragma once
// Starts for a frame's articulated fit from its detected extremities (detection/extremities.h;
// ours, beyond paper Sec. 4.3): the tracked pose with its limbs reaching for the hands and feet
// found in this frame's voxels, so a limb that the prediction lost, or that locked on to the wrong
// voxels, has a start near where the data show it. Left from right is not detected, so there are
// several: the assignment nearest the pose's own wrists and ankles, and that one with the arms'
// sides swapped and with the legs' sides swapped. The fit's cost chooses among them and the
// prediction-based starts (tracker.cpp).

#include <vector>

#include "voxcap/core/skeleton.h"
#include "voxcap/detection/extremities.h"

namespace voxcap {

// `pose` (complete) with its limbs reaching for the detection's hands and feet, each limb keeping
// its bend's side; the chains in `held` (bit i: kLimbChains[i], body_model.h) are left as they
// are. Empty when the detection found no feet.
std::vector<Skeleton> detectionSeeds(const BodyDetection& detection, const Skeleton& pose,
                                     unsigned held = 0);

// `pose` (complete) with both arms, but those in `held`, hanging straight along the torso's axis
// from their shoulders: an arm held against the body leaves no hand for the detection to find,
// and hanging is the pose such an arm most often takes.
Skeleton hangingArms(const Skeleton& pose, unsigned held = 0);

}  // namespace voxcap

#pragma once
// BVH export of a tracked skeleton for Blender and other tools: Y up, metres, facing +Z (voxcap's
// world turned as a BVH importer expects: (x, y, z)_world -> (x, z, -y)_file), at the sequence's
// rate.
//
// Hierarchy (Motionbuilder names, so voxcap's own reader and most retargeters map it by name):
//   Hips (root: pelvis position, rotation from the hip line and the spine)
//     LeftUpLeg -> LeftLeg -> LeftFoot (End Site)          and the right side
//     Spine (at the pelvis) -> Neck -> Head (End Site: the head centre is midway, as the spec says)
//                                   -> LeftShoulder (at the neck) -> LeftArm -> LeftForeArm ->
//                                   LeftHand
// Offsets are the subject's own bone lengths (medians over the sequence) along a T-pose rest. Every
// bone has its own joint, so each frame's joint positions are reproduced exactly when the bone
// lengths are constant. Twist about a bone follows its parent by the smallest rotation (the
// consistent twist choice); channels are Zrotation Xrotation Yrotation. Frames without a pose
// repeat the nearest earlier pose (the first pose before any).

#include <string>

#include "voxcap/io/pose_track.h"

namespace voxcap {

std::string bvhText(const PoseTrack& track);
// Atomic write; throws voxcap::Error when the track has no pose at all or the file cannot be
// written.
void writeBvh(const std::string& path, const PoseTrack& track);

}  // namespace voxcap

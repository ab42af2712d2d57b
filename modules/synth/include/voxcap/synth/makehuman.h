#pragma once
// The CC0 MakeHuman body (../shared/data/body) as a synthetic subject: its skin mesh, shaped by the
// macro targets (gender, weight, muscle), with the 31-bone CMU Motionbuilder rig and its skin
// weights, in voxcap's world (Z up, metres; the asset files are Y up in decimetres, facing +Z,
// which becomes facing -Y as for BVH clips).
//
// A pose is a world rotation per bone (the change from the rest A-pose) and the posed bone heads;
// the mesh follows by linear-blend skinning, v' = sum_b w_b (D_b (v - h_b) + h'_b), and the
// ground-truth joints are read off the posed rig (see rigJoints).

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/skeleton.h"

namespace voxcap {

struct BvhClip;

// Body shape, MakeHuman's macro sliders: gender 0 = female .. 1 = male, weight 0 .. 1 (0.5
// average), muscle 0 .. 0.5 (0.5 average; the shared assets have no max-muscle targets), and an
// optional height in metres (0: the asset's own ~1.67 m) reached by uniform scaling.
struct MakeHumanShape {
  double gender = 0.5;
  double weight = 0.5;
  double muscle = 0.5;
  double height = 0.0;
};
// Parses "gender=1,weight=0.7,height=1.8"; throws voxcap::Error naming the valid keys and ranges.
MakeHumanShape parseMakeHumanShape(const std::string& text);

struct RigBone {
  std::string name;
  int parent = -1;            // parents come before children
  Eigen::Vector3d head_rest;  // world, metres
  Eigen::Vector3d tail_rest;
  BodyPart part = BodyPart::None;  // the tracker part whose skin this bone moves
};

struct SkinInfluence {
  int bone;
  float weight;  // normalised per vertex
};

struct MakeHumanBody {
  std::vector<Eigen::Vector3d> rest_vertices;          // the skin ("body" group) only
  std::vector<std::array<int, 3>> triangles;           // quads split in two
  std::vector<std::vector<SkinInfluence>> influences;  // per vertex
  std::vector<BodyPart> vertex_part;                   // the part of the bone that weighs most
  std::vector<RigBone> bones;
  // Where along the Head bone (0 at its head, 1 at its tail) the head joint lies: at the eyes'
  // height, the spec's "centre of the head, midway between the ears" (dataset-format.md).
  double head_centre_along = 0.5;
  int boneIndex(const std::string& name) const;  // -1 if absent
  double height() const;                         // of the rest mesh, metres
};

// Loads and shapes the body from an asset folder; throws voxcap::Error naming the file and the
// problem when a file is missing or malformed.
MakeHumanBody loadMakeHuman(const std::string& asset_dir, const MakeHumanShape& shape = {});
// ../shared/data/body relative to the working directory or its parents, or "" if none is found.
std::string defaultMakeHumanAssets();

struct RigPose {
  std::vector<Eigen::Matrix3d> rotation;  // per bone: world rotation from rest
  std::vector<Eigen::Vector3d> head;      // per bone: posed head, world
};

RigPose restPose(const MakeHumanBody& body);
// Retargets a 15-joint pose by bone directions: each limb bone turns (by the smallest rotation from
// its parent's frame, the consistent twist choice) to point along the target's segment; pelvis and
// chest follow the target's hip and shoulder lines; hands, feet, clavicles and fingers keep their
// rest angle to their parent. The pelvis goes to `root_scale` times the target's pelvis.
RigPose retargetByDirections(const MakeHumanBody& body, const Skeleton& target, double root_scale);
// Retargets one frame of a Motionbuilder-named BVH clip by bone names: each rig bone takes the
// world rotation of the BVH joint of the same name, after a fixed rest alignment (the smallest
// rotation from the rig's rest bone to the clip's rest bone). `file_to_world` maps the clip's Y-up
// axes and unit to voxcap's world (see motion.h); the root goes to file_to_world(root) *
// root_scale.
RigPose retargetByNames(const MakeHumanBody& body, const BvhClip& clip, int frame,
                        const Eigen::Matrix3d& file_to_world, double root_scale);
// Whether every rig bone (except fingers and thumbs) has a namesake in the clip.
bool rigNamesMatch(const MakeHumanBody& body, const BvhClip& clip);

// Between two poses (t in [0, 1]): rotations by slerp, the root linearly, heads by the rig.
RigPose blendPoses(const MakeHumanBody& body, const RigPose& a, const RigPose& b, double t);

// Moves the whole pose by `shift` (world).
void translate(RigPose& pose, const Eigen::Vector3d& shift);

// The 15 joints of the dataset spec from a posed rig: head = middle of the Head bone, neck = head
// of Neck, pelvis = midpoint of the two hip joint centres, shoulders/elbows/wrists = heads of
// *Arm/*ForeArm/*Hand, hips/knees/ankles = heads of *UpLeg/*Leg/*Foot.
Skeleton rigJoints(const MakeHumanBody& body, const RigPose& pose);

// Linear-blend skinning of the rest mesh.
void skin(const MakeHumanBody& body, const RigPose& pose, std::vector<Eigen::Vector3d>& vertices);

}  // namespace voxcap

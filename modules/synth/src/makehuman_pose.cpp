// Posing the MakeHuman rig (retargeting) and skinning its mesh.

#include <Eigen/Geometry>
#include <cmath>
#include <map>

#include "voxcap/core/rotation.h"
#include "voxcap/motion/bvh.h"
#include "voxcap/synth/makehuman.h"

namespace voxcap {
namespace {

// An orthonormal frame: x along `lateral`, z along `up` made orthogonal to it.
Eigen::Matrix3d frameOf(const Eigen::Vector3d& lateral, const Eigen::Vector3d& up) {
  const Eigen::Vector3d x = lateral.normalized();
  const Eigen::Vector3d z = (up - up.dot(x) * x).normalized();
  Eigen::Matrix3d f;
  f.col(0) = x;
  f.col(1) = z.cross(x);
  f.col(2) = z;
  return f;
}

Eigen::Matrix3d slerp(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double t) {
  return Eigen::Quaterniond(a).slerp(t, Eigen::Quaterniond(b)).toRotationMatrix();
}

// Posed heads by forward kinematics from the root's posed head and every bone's rotation.
void placeHeads(const MakeHumanBody& body, RigPose& pose) {
  for (std::size_t b = 0; b < body.bones.size(); ++b) {
    const int p = body.bones[b].parent;
    if (p < 0) continue;
    pose.head[b] =
        pose.head[p] + pose.rotation[p] * (body.bones[b].head_rest - body.bones[p].head_rest);
  }
}

// How a bone moves when retargeting by directions.
struct DirectionRule {
  enum Kind { Pelvis, Chest, Spine, Segment, Inherit } kind = Inherit;
  double spine_t = 0;  // Spine: the blend from pelvis (0) to chest (1)
  Joint from = Joint::Pelvis, to = Joint::Pelvis;
};

DirectionRule directionRule(const std::string& bone) {
  using R = DirectionRule;
  static const std::map<std::string, R> rules = {
      {"Hips", {R::Pelvis}},
      {"LowerBack", {R::Spine, 1.0 / 3}},
      {"Spine", {R::Spine, 2.0 / 3}},
      {"Spine1", {R::Chest}},
      {"Neck", {R::Segment, 0, Joint::Neck, Joint::Head}},
      {"Neck1", {R::Segment, 0, Joint::Neck, Joint::Head}},
      {"Head", {R::Segment, 0, Joint::Neck, Joint::Head}},
      {"LeftArm", {R::Segment, 0, Joint::LShoulder, Joint::LElbow}},
      {"LeftForeArm", {R::Segment, 0, Joint::LElbow, Joint::LWrist}},
      {"RightArm", {R::Segment, 0, Joint::RShoulder, Joint::RElbow}},
      {"RightForeArm", {R::Segment, 0, Joint::RElbow, Joint::RWrist}},
      {"LeftUpLeg", {R::Segment, 0, Joint::LHip, Joint::LKnee}},
      {"LeftLeg", {R::Segment, 0, Joint::LKnee, Joint::LAnkle}},
      {"RightUpLeg", {R::Segment, 0, Joint::RHip, Joint::RKnee}},
      {"RightLeg", {R::Segment, 0, Joint::RKnee, Joint::RAnkle}},
  };
  const auto it = rules.find(bone);
  return it == rules.end() ? R{} : it->second;
}

// The clip's name for a rig bone (the rig calls the index finger LeftHandFinger1).
std::string clipName(const std::string& bone) {
  if (bone == "LeftHandFinger1") return "LeftHandIndex1";
  if (bone == "RightHandFinger1") return "RightHandIndex1";
  return bone;
}

bool isFinger(const std::string& bone) {
  return bone.find("Finger") != std::string::npos || bone.find("Thumb") != std::string::npos;
}

}  // namespace

RigPose restPose(const MakeHumanBody& body) {
  RigPose pose;
  pose.rotation.assign(body.bones.size(), Eigen::Matrix3d::Identity());
  for (const RigBone& b : body.bones) pose.head.push_back(b.head_rest);
  return pose;
}

Skeleton rigJoints(const MakeHumanBody& body, const RigPose& pose) {
  Skeleton s;
  auto head = [&](const char* bone) { return pose.head.at(body.boneIndex(bone)); };
  const int h = body.boneIndex("Head");
  const Eigen::Vector3d head_tail =
      pose.head[h] + pose.rotation[h] * (body.bones[h].tail_rest - body.bones[h].head_rest);
  s.set(Joint::Head, pose.head[h] + body.head_centre_along * (head_tail - pose.head[h]));
  // Every other joint is the head of one bone.
  static const std::pair<Joint, const char*> at_bone_head[] = {
      {Joint::Neck, "Neck"},           {Joint::LShoulder, "LeftArm"},
      {Joint::RShoulder, "RightArm"},  {Joint::LElbow, "LeftForeArm"},
      {Joint::RElbow, "RightForeArm"}, {Joint::LWrist, "LeftHand"},
      {Joint::RWrist, "RightHand"},    {Joint::LHip, "LeftUpLeg"},
      {Joint::RHip, "RightUpLeg"},     {Joint::LKnee, "LeftLeg"},
      {Joint::RKnee, "RightLeg"},      {Joint::LAnkle, "LeftFoot"},
      {Joint::RAnkle, "RightFoot"}};
  for (const auto& [joint, bone] : at_bone_head) s.set(joint, head(bone));
  s.set(Joint::Pelvis, 0.5 * (s[Joint::LHip] + s[Joint::RHip]));
  return s;
}

RigPose retargetByDirections(const MakeHumanBody& body, const Skeleton& target, double root_scale) {
  const Skeleton rest = rigJoints(body, restPose(body));
  auto pelvisFrame = [](const Skeleton& s) {
    return frameOf(s[Joint::LHip] - s[Joint::RHip], s[Joint::Neck] - s[Joint::Pelvis]);
  };
  auto chestFrame = [](const Skeleton& s) {
    return frameOf(s[Joint::LShoulder] - s[Joint::RShoulder], s[Joint::Neck] - s[Joint::Pelvis]);
  };
  const Eigen::Matrix3d pelvis = pelvisFrame(target) * pelvisFrame(rest).transpose();
  const Eigen::Matrix3d chest = chestFrame(target) * chestFrame(rest).transpose();

  RigPose pose = restPose(body);
  for (std::size_t b = 0; b < body.bones.size(); ++b) {
    const int p = body.bones[b].parent;
    const Eigen::Matrix3d parent = p < 0 ? Eigen::Matrix3d::Identity() : pose.rotation[p];
    const DirectionRule rule = directionRule(body.bones[b].name);
    switch (rule.kind) {
      case DirectionRule::Pelvis:
        pose.rotation[b] = pelvis;
        break;
      case DirectionRule::Chest:
        pose.rotation[b] = chest;
        break;
      case DirectionRule::Spine:
        pose.rotation[b] = slerp(pelvis, chest, rule.spine_t);
        break;
      case DirectionRule::Inherit:
        pose.rotation[b] = parent;
        break;
      case DirectionRule::Segment: {
        const Eigen::Vector3d rest_dir = parent * (rest[rule.to] - rest[rule.from]);
        pose.rotation[b] = rotationBetween(rest_dir, target[rule.to] - target[rule.from]) * parent;
        break;
      }
    }
  }
  const int root = 0;  // the Hips bone: the only one without a parent
  pose.head[root] = root_scale * target[Joint::Pelvis] -
                    pelvis * (rest[Joint::Pelvis] - body.bones[root].head_rest);
  placeHeads(body, pose);
  return pose;
}

bool rigNamesMatch(const MakeHumanBody& body, const BvhClip& clip) {
  for (const RigBone& b : body.bones)
    if (!isFinger(b.name) && clip.jointIndex(clipName(b.name)) < 0) return false;
  return true;
}

RigPose retargetByNames(const MakeHumanBody& body, const BvhClip& clip, int frame,
                        const Eigen::Matrix3d& file_to_world, double root_scale) {
  const Eigen::Matrix3d axes = file_to_world / file_to_world.col(0).norm();  // the rotation part
  const std::vector<Eigen::Isometry3d> global = clip.globalTransforms(frame);
  RigPose pose = restPose(body);
  for (std::size_t b = 0; b < body.bones.size(); ++b) {
    const RigBone& bone = body.bones[b];
    const int p = bone.parent;
    const int j = clip.jointIndex(clipName(bone.name));
    if (j < 0) {
      pose.rotation[b] = p < 0 ? Eigen::Matrix3d::Identity() : pose.rotation[p];
      continue;
    }
    // The clip's rest bone out of joint j: towards the child the rig also has, else its End Site.
    Eigen::Vector3d clip_dir = Eigen::Vector3d::Zero();
    for (std::size_t c = 0; c < body.bones.size(); ++c) {
      if (body.bones[c].parent != static_cast<int>(b)) continue;
      const int cj = clip.jointIndex(clipName(body.bones[c].name));
      if (cj >= 0 && clip.joints[cj].parent == j && clip.joints[cj].offset.norm() > 1e-9) {
        clip_dir = clip.joints[cj].offset;
        break;
      }
    }
    if (clip_dir.norm() < 1e-9 && clip.joints[j].end_site) clip_dir = *clip.joints[j].end_site;
    const Eigen::Matrix3d align = rotationBetween(bone.tail_rest - bone.head_rest, axes * clip_dir);
    pose.rotation[b] = axes * global[j].linear() * axes.transpose() * align;
  }
  const int root_joint = clip.jointIndex(clipName(body.bones[0].name));
  pose.head[0] =
      root_joint < 0
          ? body.bones[0].head_rest
          : Eigen::Vector3d(root_scale * (file_to_world * global[root_joint].translation()));
  placeHeads(body, pose);
  return pose;
}

RigPose blendPoses(const MakeHumanBody& body, const RigPose& a, const RigPose& b, double t) {
  RigPose out = a;
  for (std::size_t i = 0; i < out.rotation.size(); ++i)
    out.rotation[i] = slerp(a.rotation[i], b.rotation[i], t);
  out.head[0] = (1 - t) * a.head[0] + t * b.head[0];
  placeHeads(body, out);
  return out;
}

void translate(RigPose& pose, const Eigen::Vector3d& shift) {
  for (Eigen::Vector3d& h : pose.head) h += shift;
}

void skin(const MakeHumanBody& body, const RigPose& pose, std::vector<Eigen::Vector3d>& vertices) {
  // Per bone: x' = D x + (h' - D h).
  std::vector<Eigen::Vector3d> offset(body.bones.size());
  for (std::size_t b = 0; b < body.bones.size(); ++b)
    offset[b] = pose.head[b] - pose.rotation[b] * body.bones[b].head_rest;
  vertices.resize(body.rest_vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (const SkinInfluence& i : body.influences[v])
      x += i.weight * (pose.rotation[i.bone] * body.rest_vertices[v] + offset[i.bone]);
    vertices[v] = x;
  }
}

}  // namespace voxcap

#pragma once
// Biovision Hierarchy (BVH) motion files: the skeleton (OFFSET, CHANNELS in any per-joint order,
// End Sites) and the frames, with forward kinematics. Units and axes are the file's own; see
// motion.h for the conversion to voxcap's world (Z up, metres).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace voxcap {

enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

struct BvhJoint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<BvhChannel> channels;
  int first_channel = 0;                    // index of its first value in a frame line
  std::optional<Eigen::Vector3d> end_site;  // offset of its End Site, if any
};

struct BvhClip {
  std::vector<BvhJoint> joints;  // parents come before children
  double frame_time = 0.0;       // seconds
  int channel_count = 0;
  std::vector<std::vector<double>> frames;

  int frameCount() const { return static_cast<int>(frames.size()); }
  double fps() const { return frame_time > 0 ? 1.0 / frame_time : 0.0; }
  int jointIndex(const std::string& name) const;  // -1 if absent
  // World positions (file units and axes) of every joint for one frame; end_sites[j] is the End
  // Site of joint j (or its own position when it has none). Rotations compose in the order the
  // joint's CHANNELS line lists them (R = Rz * Ry * Rx for "Zrotation Yrotation Xrotation").
  void positions(int frame, std::vector<Eigen::Vector3d>& joints,
                 std::vector<Eigen::Vector3d>& end_sites) const;
  // Each joint's world transform (file units and axes) for one frame: its rotation turns the
  // joint's outgoing bones from their rest OFFSET directions.
  std::vector<Eigen::Isometry3d> globalTransforms(int frame) const;
};

// Throws voxcap::Error with "<file>:<line>: <problem>" on malformed input.
BvhClip readBvh(const std::string& path);
BvhClip parseBvh(const std::string& text, const std::string& name);

}  // namespace voxcap

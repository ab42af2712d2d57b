#include "voxcap/exports/bvh_export.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdio>
#include <map>

#include "voxcap/core/error.h"
#include "voxcap/core/rotation.h"
#include "voxcap/io/atomic_file.h"

namespace voxcap {
namespace {

// voxcap's world (Z up, facing -Y) to the file's axes (Y up, facing +Z): (x, y, z) -> (x, z, -y).
Eigen::Vector3d toFile(const Eigen::Vector3d& w) { return {w.x(), w.z(), -w.y()}; }

// One exported joint: where it sits (its parent's rest frame: offset_dir times the subject's length
// of the segment length_from -> length_to), and what turns it: its rotation takes `rest_dir` onto
// the pose's segment from -> to (from == to: it keeps its parent's rotation).
struct BvhBone {
  const char* name;
  int parent;
  Eigen::Vector3d offset_dir;
  Joint length_from, length_to;  // equal: the joint sits on its parent
  Eigen::Vector3d rest_dir;
  Joint from, to;
  const char* end_site = nullptr;  // "head", "foot", "hand": an End Site follows
};

const Eigen::Vector3d kUp(0, 1, 0), kDown(0, -1, 0), kLeft(1, 0, 0), kRight(-1, 0, 0),
    kNone(0, 0, 0);
constexpr Joint P = Joint::Pelvis, N = Joint::Neck;

const std::vector<BvhBone>& bones() {
  using J = Joint;
  static const std::vector<BvhBone> b = {
      {"Hips", -1, kNone, P, P, kUp, P, P},  // the root's rotation is the pelvis frame
      {"LeftUpLeg", 0, kLeft, P, J::LHip, kDown, J::LHip, J::LKnee},
      {"LeftLeg", 1, kDown, J::LHip, J::LKnee, kDown, J::LKnee, J::LAnkle},
      {"LeftFoot", 2, kDown, J::LKnee, J::LAnkle, kDown, P, P, "foot"},
      {"RightUpLeg", 0, kRight, P, J::RHip, kDown, J::RHip, J::RKnee},
      {"RightLeg", 4, kDown, J::RHip, J::RKnee, kDown, J::RKnee, J::RAnkle},
      {"RightFoot", 5, kDown, J::RKnee, J::RAnkle, kDown, P, P, "foot"},
      {"Spine", 0, kNone, P, P, kUp, P, N},
      {"Neck", 7, kUp, P, N, kUp, P, P},
      {"Head", 8, kNone, N, N, kUp, N, J::Head, "head"},
      {"LeftShoulder", 8, kNone, N, N, kLeft, N, J::LShoulder},
      {"LeftArm", 10, kLeft, N, J::LShoulder, kLeft, J::LShoulder, J::LElbow},
      {"LeftForeArm", 11, kLeft, J::LShoulder, J::LElbow, kLeft, J::LElbow, J::LWrist},
      {"LeftHand", 12, kLeft, J::LElbow, J::LWrist, kLeft, P, P, "hand"},
      {"RightShoulder", 8, kNone, N, N, kRight, N, J::RShoulder},
      {"RightArm", 14, kRight, N, J::RShoulder, kRight, J::RShoulder, J::RElbow},
      {"RightForeArm", 15, kRight, J::RShoulder, J::RElbow, kRight, J::RElbow, J::RWrist},
      {"RightHand", 16, kRight, J::RElbow, J::RWrist, kRight, P, P, "hand"},
  };
  return b;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Each frame's pose, gaps filled from the nearest earlier pose (the first pose before any).
std::vector<Skeleton> filledPoses(const PoseTrack& track) {
  std::vector<Skeleton> out;
  const Skeleton* last = nullptr;
  for (const PoseRecord& r : track.frames)
    if (r.pose.complete()) {
      last = &r.pose;
      break;
    }
  if (!last) throw Error("BVH export: the sequence has no complete pose");
  for (const PoseRecord& r : track.frames) {
    if (r.pose.complete()) last = &r.pose;
    out.push_back(*last);
  }
  return out;
}

}  // namespace

std::string bvhText(const PoseTrack& track) {
  const std::vector<Skeleton> poses = filledPoses(track);
  const auto& bs = bones();
  // The subject's bone lengths: medians over the sequence.
  std::vector<double> length(bs.size(), 0.0);
  std::vector<double> head_len;
  for (std::size_t b = 0; b < bs.size(); ++b) {
    if (bs[b].length_from == bs[b].length_to) continue;
    std::vector<double> l;
    for (const Skeleton& s : poses) l.push_back((s[bs[b].length_to] - s[bs[b].length_from]).norm());
    length[b] = median(l);
  }
  for (const Skeleton& s : poses) head_len.push_back((s[Joint::Head] - s[Joint::Neck]).norm());

  std::string out = "HIERARCHY\n";
  char buf[256];
  auto indent = [](int depth) { return std::string(2 * depth, ' '); };
  // Joints are listed depth first: a joint closes when the next one is not its descendant.
  std::vector<int> open;
  auto isAncestor = [&](int a, int b) {
    for (int p = bs[b].parent; p >= 0; p = bs[p].parent)
      if (p == a) return true;
    return false;
  };
  for (std::size_t b = 0; b < bs.size(); ++b) {
    while (!open.empty() && !isAncestor(open.back(), static_cast<int>(b))) {
      open.pop_back();
      out += indent(static_cast<int>(open.size())) + "}\n";
    }
    const int d = static_cast<int>(open.size());
    const Eigen::Vector3d o = bs[b].offset_dir * length[b];
    out += indent(d) + (b == 0 ? "ROOT " : "JOINT ") + bs[b].name + "\n" + indent(d) + "{\n";
    std::snprintf(buf, sizeof(buf), "%sOFFSET %.6f %.6f %.6f\n", indent(d + 1).c_str(), o.x(),
                  o.y(), o.z());
    out += buf;
    out += indent(d + 1) +
           (b == 0 ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                   : "CHANNELS 3 Zrotation Xrotation Yrotation\n");
    if (bs[b].end_site) {
      const std::string es = bs[b].end_site;
      const Eigen::Vector3d e = es == "head"   ? Eigen::Vector3d(0, 2 * median(head_len), 0)
                                : es == "foot" ? Eigen::Vector3d(0, -0.06, 0.12)
                                               : Eigen::Vector3d(bs[b].rest_dir * 0.08);
      out += indent(d + 1) + "End Site\n" + indent(d + 1) + "{\n";
      std::snprintf(buf, sizeof(buf), "%sOFFSET %.6f %.6f %.6f\n", indent(d + 2).c_str(), e.x(),
                    e.y(), e.z());
      out += buf + indent(d + 1) + "}\n";
    }
    open.push_back(static_cast<int>(b));
  }
  while (!open.empty()) {
    open.pop_back();
    out += indent(static_cast<int>(open.size())) + "}\n";
  }

  std::snprintf(buf, sizeof(buf), "MOTION\nFrames: %zu\nFrame Time: %.8f\n", poses.size(),
                1.0 / track.fps);
  out += buf;
  std::vector<Eigen::Matrix3d> global(bs.size());
  for (const Skeleton& s : poses) {
    std::string line;
    for (std::size_t b = 0; b < bs.size(); ++b) {
      const Eigen::Matrix3d parent =
          bs[b].parent < 0 ? Eigen::Matrix3d::Identity() : global[bs[b].parent];
      if (b == 0) {
        // Pelvis frame: x along the hip line (subject's left), y up the spine, z forwards.
        const Eigen::Vector3d x = toFile(s[Joint::LHip] - s[Joint::RHip]).normalized();
        Eigen::Vector3d y = toFile(s[Joint::Neck] - s[Joint::Pelvis]);
        y = (y - y.dot(x) * x).normalized();
        global[b].col(0) = x;
        global[b].col(1) = y;
        global[b].col(2) = x.cross(y);
        const Eigen::Vector3d root = toFile(s[Joint::Pelvis]);
        std::snprintf(buf, sizeof(buf), "%.6f %.6f %.6f", root.x(), root.y(), root.z());
        line += buf;
      } else if (bs[b].from != bs[b].to) {
        global[b] =
            rotationBetween(parent * bs[b].rest_dir, toFile(s[bs[b].to] - s[bs[b].from])) * parent;
      } else {
        global[b] = parent;
      }
      const Eigen::Matrix3d local = parent.transpose() * global[b];
      const Eigen::Vector3d zxy = local.eulerAngles(2, 0, 1) * 180.0 / M_PI;  // local = Rz Rx Ry
      std::snprintf(buf, sizeof(buf), " %.5f %.5f %.5f", zxy[0], zxy[1], zxy[2]);
      line += buf;
    }
    out += line + "\n";
  }
  return out;
}

void writeBvh(const std::string& path, const PoseTrack& track) {
  writeTextFile(path, bvhText(track));
}

}  // namespace voxcap

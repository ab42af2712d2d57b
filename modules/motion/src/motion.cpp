#include "voxcap/motion/motion.h"

#include <algorithm>
#include <cmath>

#include "voxcap/core/error.h"

namespace voxcap {
namespace {

// Names of the 15 joints per scheme, in Joint order. Pelvis is computed from the hips; head from
// the head joint and its end (see headCentre).
struct Scheme {
  const char* name;
  const char* names[kNumJoints];
};
const Scheme kSchemes[] = {
    {"motionbuilder",
     {"Head", "Neck", "", "LeftArm", "RightArm", "LeftForeArm", "RightForeArm", "LeftHand",
      "RightHand", "LeftUpLeg", "RightUpLeg", "LeftLeg", "RightLeg", "LeftFoot", "RightFoot"}},
    {"3dsmax",
     {"Head", "lowerneck", "", "LeftShoulder", "RightShoulder", "LeftElbow", "RightElbow",
      "LeftWrist", "RightWrist", "LeftHip", "RightHip", "LeftKnee", "RightKnee", "LeftAnkle",
      "RightAnkle"}},
    {"daz",
     {"head", "neck", "", "lShldr", "rShldr", "lForeArm", "rForeArm", "lHand", "rHand", "lThigh",
      "rThigh", "lShin", "rShin", "lFoot", "rFoot"}},
    {"asf",
     {"head", "lowerneck", "", "lhumerus", "rhumerus", "lradius", "rradius", "lwrist", "rwrist",
      "lfemur", "rfemur", "ltibia", "rtibia", "lfoot", "rfoot"}},
};

const Scheme& schemeOf(const BvhClip& clip) {
  std::string report;
  for (const Scheme& s : kSchemes) {
    std::string missing;
    for (const char* n : s.names)
      if (*n && clip.jointIndex(n) < 0) missing += std::string(missing.empty() ? "" : ", ") + n;
    if (missing.empty()) return s;
    report += std::string(report.empty() ? "" : "; ") + s.name + " lacks " + missing;
  }
  throw Error("BVH skeleton matches no known naming scheme (" + report + ")");
}

Eigen::Vector3d toWorld(const Eigen::Vector3d& v) { return bvhAxesToWorld() * v; }

}  // namespace

Eigen::Matrix3d bvhAxesToWorld() {
  Eigen::Matrix3d a;
  a << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return a;
}

std::string bvhNamingScheme(const BvhClip& clip) { return schemeOf(clip).name; }

Skeleton bvhFrameJoints(const BvhClip& clip, int frame) {
  const Scheme& s = schemeOf(clip);
  std::vector<Eigen::Vector3d> pos, ends;
  clip.positions(frame, pos, ends);
  Skeleton out;
  for (int j = 0; j < kNumJoints; ++j)
    if (*s.names[j]) out.set(static_cast<Joint>(j), pos[clip.jointIndex(s.names[j])]);
  // Pelvis: the midpoint of the hip joint centres (dataset spec).
  out.set(Joint::Pelvis, 0.5 * (out[Joint::LHip] + out[Joint::RHip]));
  // Head centre: midway between the head joint and its End Site; without one (Daz: the eyes are its
  // children), the head joint raised by the children's height above it along the neck-head axis.
  const int h = clip.jointIndex(s.names[idx(Joint::Head)]);
  if (clip.joints[h].end_site) {
    out.set(Joint::Head, 0.5 * (pos[h] + ends[h]));
  } else {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int n = 0;
    for (std::size_t c = 0; c < clip.joints.size(); ++c)
      if (clip.joints[c].parent == h) mean += pos[c], ++n;
    if (n > 0) {
      mean /= n;
      const Eigen::Vector3d axis = (pos[h] - out[Joint::Neck]).normalized();
      out.set(Joint::Head, pos[h] + axis * (mean - pos[h]).dot(axis));
    }
  }
  return out;
}

double guessMetresPerUnit(const BvhClip& clip) {
  if (clip.frames.empty()) return 1.0;
  // Height of the first frame from ankles to head, with a margin for feet and the top of the head.
  const Skeleton s = bvhFrameJoints(clip, 0);
  const double ankle_y = std::min(s[Joint::LAnkle].y(), s[Joint::RAnkle].y());
  const double span = (s[Joint::Head].y() - ankle_y) * 1.13;
  double best = 1.0, best_cost = 1e9;
  for (double unit : {0.0564444, 0.01, 1.0, 0.001, 0.0254}) {
    const double cost = std::fabs(std::log(span * unit / 1.72));
    if (cost < best_cost) best = unit, best_cost = cost;
  }
  return best;
}

bool isTPose(const Skeleton& s) {
  // Both arms straight out sideways: wrists at shoulder height, far apart.
  const double span = (s[Joint::LWrist] - s[Joint::RWrist]).norm();
  const double shoulders = (s[Joint::LShoulder] - s[Joint::RShoulder]).norm();
  const double arm = s.boneLength(Joint::LElbow) + s.boneLength(Joint::LWrist);
  const double drop = std::max(std::fabs(s[Joint::LWrist].y() - s[Joint::LShoulder].y()),
                               std::fabs(s[Joint::RWrist].y() - s[Joint::RShoulder].y()));
  return span > shoulders + 1.8 * arm && drop < 0.25 * arm;
}

namespace {

// The largest joint displacement between two frames (file units).
double largestStep(const Skeleton& a, const Skeleton& b) {
  double step = 0;
  for (int j = 0; j < kNumJoints; ++j)
    if (a.valid[j] && b.valid[j]) step = std::max(step, (b.position[j] - a.position[j]).norm());
  return step;
}

}  // namespace

int leadingRestFrames(const BvhClip& clip) {
  const int n = clip.frameCount();
  if (n < 3) return 0;
  std::vector<Skeleton> s;
  for (int f = 0; f < std::min(n, 32); ++f) s.push_back(bvhFrameJoints(clip, f));
  std::vector<double> steps;  // steps[k]: frame k to k + 1
  for (std::size_t k = 0; k + 1 < s.size(); ++k) steps.push_back(largestStep(s[k], s[k + 1]));
  std::vector<double> later(steps.begin() + 1, steps.end());
  std::nth_element(later.begin(), later.begin() + later.size() / 2, later.end());
  const double typical = later[later.size() / 2];
  const double arm = s[1].boneLength(Joint::LElbow) + s[1].boneLength(Joint::LWrist);
  // Frame 0 is a rest pose: a T-pose followed by motion, or any pose followed by a jump far larger
  // than the clip's own steps (the Daz files' rest arms hang a little).
  const bool rest =
      (isTPose(s[0]) && !isTPose(s[1])) || (steps[0] > 0.1 * arm && steps[0] > 5 * typical);
  if (!rest) return 0;
  // Some exports blend out of the rest pose over a few frames: those are not motion either.
  int first = 1;
  while (first < 8 && first < static_cast<int>(steps.size()) && steps[first] > 4 * typical) ++first;
  return first;
}

Motion motionFromBvh(const BvhClip& clip, const BvhImportOptions& opt) {
  if (clip.frames.empty()) throw Error("BVH has no frames");
  const double unit = opt.metres_per_unit > 0 ? opt.metres_per_unit : guessMetresPerUnit(clip);
  int first = 0;
  if (opt.skip_tpose == 1)
    first = 1;
  else if (opt.skip_tpose < 0)
    first = leadingRestFrames(clip);
  Motion native;
  native.fps = clip.fps();
  for (int f = first; f < clip.frameCount(); ++f) {
    Skeleton s = bvhFrameJoints(clip, f);
    for (int j = 0; j < kNumJoints; ++j)
      if (s.valid[j]) s.position[j] = toWorld(s.position[j]) * unit;
    native.frames.push_back(s);
  }
  return resample(native, opt.fps);
}

Motion resample(const Motion& motion, double fps) {
  if (!(fps > 0)) throw Error("frame rate must be positive");
  // Rates within 0.1% are the same rate (BVH frame times are rounded: .0083333 s is 120 Hz).
  if (motion.frames.empty() || std::fabs(fps - motion.fps) < 1e-3 * fps) {
    Motion m = motion;
    m.fps = fps;
    return m;
  }
  Motion out;
  out.fps = fps;
  const double duration = (motion.frameCount() - 1) / motion.fps;
  const int n = static_cast<int>(std::floor(duration * fps + 1e-3)) + 1;
  for (int i = 0; i < n; ++i) {
    const double src = i / fps * motion.fps;
    const int a = std::min(static_cast<int>(std::floor(src)), motion.frameCount() - 1);
    const int b = std::min(a + 1, motion.frameCount() - 1);
    const double w = src - a;
    Skeleton s;
    for (int j = 0; j < kNumJoints; ++j) {
      if (!motion.frames[a].valid[j] || !motion.frames[b].valid[j]) continue;
      s.set(static_cast<Joint>(j),
            (1 - w) * motion.frames[a].position[j] + w * motion.frames[b].position[j]);
    }
    out.frames.push_back(s);
  }
  return out;
}

}  // namespace voxcap

#include "subject.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "voxcap/core/error.h"
#include "voxcap/synth/makehuman.h"
#include "voxcap/synth/mesh_renderer.h"
#include "voxcap/synth/procedural_body.h"
#include "voxcap/synth/renderer.h"

namespace voxcap {
namespace {

double legLength(const Skeleton& s) {
  return 0.5 *
         ((s[Joint::LKnee] - s[Joint::LHip]).norm() + (s[Joint::LAnkle] - s[Joint::LKnee]).norm() +
          (s[Joint::RKnee] - s[Joint::RHip]).norm() + (s[Joint::RAnkle] - s[Joint::RKnee]).norm());
}

class ProceduralSubject : public SynthSubject {
 public:
  ProceduralSubject(const SynthOptions& opt, const std::string& params, const Rig& rig)
      : build_(parseBodyBuild(params)) {
    motion_ = loadSynthMotion(opt, rig.fps, build_.height);
    if (opt.motion.rfind("builtin:", 0) != 0 && !motion_.frames.empty()) {
      // A BVH skeleton has its own size: the body's proportions follow it (the head centre stands
      // at about 0.93 of the height; the ankles at 0.075 m).
      const Skeleton& s0 = motion_.frames.front();
      const double ankle = std::min(s0[Joint::LAnkle].z(), s0[Joint::RAnkle].z());
      build_.height = std::clamp((s0[Joint::Head].z() - ankle + 0.075) / 0.93, 1.2, 2.2);
    }
    for (const Camera& cam : rig.cameras) renderers_.emplace_back(cam);
  }
  int frameCount() const override { return motion_.frameCount(); }
  double height() const override { return build_.height; }
  Skeleton pose(int frame) override {
    body_ = proceduralBody(motion_.frames.at(frame), build_);
    return motion_.frames[frame];
  }
  void render(std::size_t c, cv::Mat& mask, cv::Mat* labels, cv::Mat* shade) override {
    renderers_[c].render(body_, mask, labels, shade);
  }

 private:
  BodyBuild build_;
  Motion motion_;
  std::vector<BodyRenderer> renderers_;
  std::vector<Ellipsoid> body_;
};

class MakeHumanSubject : public SynthSubject {
 public:
  MakeHumanSubject(const SynthOptions& opt, const std::string& params, const Rig& rig) {
    const std::string assets = opt.body_assets.empty() ? defaultMakeHumanAssets() : opt.body_assets;
    body_ = loadMakeHuman(assets, parseMakeHumanShape(params));
    const Skeleton rest = rigJoints(body_, restPose(body_));
    const bool bvh = opt.motion.rfind("builtin:", 0) != 0;
    std::optional<BvhClip> clip;
    if (bvh && std::filesystem::exists(opt.motion)) clip = readBvh(opt.motion);
    if (clip && rigNamesMatch(body_, *clip)) {
      posesByNames(*clip, opt.frames, rig.fps, legLength(rest));
    } else {
      // Any other motion by bone directions, its pelvis path scaled to this body's legs.
      const Motion motion = loadSynthMotion(opt, rig.fps, body_.height());
      for (const Skeleton& s : motion.frames)
        poses_.push_back(retargetByDirections(body_, s, legLength(rest) / legLength(s)));
    }
    placeOnFloor(rest);
    for (const Camera& cam : rig.cameras) renderers_.emplace_back(cam);
  }
  int frameCount() const override { return static_cast<int>(poses_.size()); }
  double height() const override { return body_.height(); }
  Skeleton pose(int frame) override {
    skin(body_, poses_.at(frame), vertices_);
    return rigJoints(body_, poses_[frame]);
  }
  void render(std::size_t c, cv::Mat& mask, cv::Mat* labels, cv::Mat* shade) override {
    renderers_[c].render({vertices_, body_.triangles, body_.vertex_part}, mask, labels, shade);
  }

 private:
  // A Motionbuilder-named clip drives the rig bone by bone, resampled to the rig's rate (rotations
  // by slerp between the two nearest clip frames), after the leading rest frames are dropped.
  void posesByNames(const BvhClip& clip, int max_frames, double fps, double rig_leg) {
    const double unit = guessMetresPerUnit(clip);
    const Eigen::Matrix3d file_to_world = bvhAxesToWorld() * unit;
    const int lleg = clip.jointIndex("LeftLeg"), lfoot = clip.jointIndex("LeftFoot");
    const double clip_leg =
        (clip.joints[lleg].offset.norm() + clip.joints[lfoot].offset.norm()) * unit;
    const double root_scale = clip_leg > 0 ? rig_leg / clip_leg : 1.0;
    const int first = leadingRestFrames(clip);
    const double duration = (clip.frameCount() - 1 - first) * clip.frame_time;
    int n = static_cast<int>(std::floor(duration * fps + 1e-9)) + 1;
    if (max_frames > 0) n = std::min(n, max_frames);
    for (int k = 0; k < n; ++k) {
      const double src = first + k / (fps * clip.frame_time);
      const int i = std::min(static_cast<int>(std::floor(src)), clip.frameCount() - 1);
      const double t = src - i;
      RigPose a = retargetByNames(body_, clip, i, file_to_world, root_scale);
      if (t > 1e-6 && i + 1 < clip.frameCount())
        a = blendPoses(body_, a, retargetByNames(body_, clip, i + 1, file_to_world, root_scale), t);
      poses_.push_back(std::move(a));
    }
  }

  // Centres the pelvis path on the origin and stands the lower ankle at its rest height.
  void placeOnFloor(const Skeleton& rest) {
    std::vector<Skeleton> joints;
    for (const RigPose& p : poses_) joints.push_back(rigJoints(body_, p));
    const Eigen::Vector3d shift =
        floorAndCentreShift(joints, std::min(rest[Joint::LAnkle].z(), rest[Joint::RAnkle].z()));
    for (RigPose& p : poses_) translate(p, shift);
  }

  MakeHumanBody body_;
  std::vector<RigPose> poses_;
  std::vector<MeshRenderer> renderers_;
  std::vector<Eigen::Vector3d> vertices_;
};

}  // namespace

std::unique_ptr<SynthSubject> makeSubject(const SynthOptions& opt, const Rig& rig) {
  const auto colon = opt.body.find(':');
  const std::string kind = opt.body.substr(0, colon);
  const std::string params = colon == std::string::npos ? "" : opt.body.substr(colon + 1);
  if (kind == "procedural") return std::make_unique<ProceduralSubject>(opt, params, rig);
  if (kind == "makehuman") return std::make_unique<MakeHumanSubject>(opt, params, rig);
  throw Error(
      "unknown body '" + kind +
      "' (valid: procedural[:height=H,build=B], makehuman[:gender=G,weight=W,muscle=M,height=H])");
}

}  // namespace voxcap

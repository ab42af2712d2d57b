#include "voxcap/synth/generator.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "voxcap/core/body_model.h"
#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/io/dataset.h"
#include "voxcap/io/joints_csv.h"
#include "voxcap/io/rig_io.h"
#include "voxcap/motion/procedural_motion.h"
#include "voxcap/synth/noise.h"
#include "voxcap/synth/rig_presets.h"
#include "voxcap/synth/scene.h"
#include "subject.h"

namespace fs = std::filesystem;

namespace voxcap {

Motion loadSynthMotion(const SynthOptions& opt, double fps, double height) {
  if (opt.motion.rfind("builtin:", 0) == 0) {
    if (opt.frames < 1) throw Error("--frames must be at least 1 for a built-in motion");
    return builtinMotion(opt.motion.substr(8), opt.frames, fps, height);
  }
  if (!fs::exists(opt.motion))
    throw fileError(
        opt.motion,
        "motion file not found (use builtin:<walk|jog|balance|gestures|combo> or a .bvh file)");
  BvhImportOptions import;
  import.fps = fps;
  Motion m = motionFromBvh(readBvh(opt.motion), import);
  if (opt.frames > 0 && opt.frames < m.frameCount()) m.frames.resize(opt.frames);
  // Centre the path on the origin and stand the subject on the floor.
  const Eigen::Vector3d shift = floorAndCentreShift(m.frames, 0.075);
  for (Skeleton& s : m.frames)
    for (int j = 0; j < kNumJoints; ++j)
      if (s.valid[j]) s.position[j] += shift;
  return m;
}

Eigen::Vector3d floorAndCentreShift(const std::vector<Skeleton>& poses, double ankle_height) {
  if (poses.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  std::vector<double> ankle_z;
  for (const Skeleton& s : poses) {
    lo = lo.cwiseMin(s[Joint::Pelvis].head<2>());
    hi = hi.cwiseMax(s[Joint::Pelvis].head<2>());
    ankle_z.push_back(std::min(s[Joint::LAnkle].z(), s[Joint::RAnkle].z()));
  }
  std::sort(ankle_z.begin(), ankle_z.end());
  return {-(lo.x() + hi.x()) / 2, -(lo.y() + hi.y()) / 2,
          ankle_height - ankle_z[ankle_z.size() / 50]};
}

SynthSummary generateDataset(const SynthOptions& opt,
                             const std::function<void(int, int)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.out.empty()) throw Error("no output folder given (--out DIR)");
  if (opt.image_format != "png" && opt.image_format != "jpg")
    throw Error("--image-format must be png or jpg, not '" + opt.image_format + "'");
  const NoisePreset noise = parseNoisePreset(opt.noise);
  Rig rig = rigPreset(opt.rig);
  if (opt.fps > 0) rig.fps = opt.fps;
  const Scene scene(parseScene(opt.scene), rig, opt.seed);
  // The subject is rendered into the lamp too, for its shadow (the lamp is no camera of the rig).
  Rig render_rig = rig;
  if (opt.images && scene.needsLampView()) render_rig.cameras.push_back(scene.lamp());
  const std::unique_ptr<SynthSubject> subject = makeSubject(opt, render_rig);
  const int frame_count = subject->frameCount();
  rig.frame_count = frame_count;
  rig.subject_height = subject->height();

  createOutputFolder(opt.out);
  writeRig((fs::path(opt.out) / "rig.yaml").string(), rig);
  for (std::size_t c = 0; c < rig.cameras.size(); ++c) {
    const Camera& cam = rig.cameras[c];
    fs::create_directories(fs::path(opt.out) / cam.name / "silhouette");
    if (opt.images) {
      fs::create_directories(fs::path(opt.out) / cam.name / "image");
      writeImageFile((fs::path(opt.out) / cam.name / "background.png").string(),
                     scene.background(c));
    }
  }

  SynthSummary summary;
  summary.cameras = static_cast<int>(rig.cameras.size());
  JointsCsvWriter truth((fs::path(opt.out) / "joints.csv").string());
  std::mt19937 rng(opt.seed);
  std::mt19937 image_rng(opt.seed * 2654435761u +
                         17u);  // its own stream: masks do not change with --images
  const int chunk_camera = static_cast<int>(opt.seed % rig.cameras.size());
  cv::Mat mask, part_labels, shade, lamp_mask;
  for (int f = 0; f < frame_count; ++f) {
    const Skeleton pose = subject->pose(f);
    if (opt.images && scene.needsLampView())
      subject->render(rig.cameras.size(), lamp_mask, nullptr, nullptr);
    for (std::size_t c = 0; c < rig.cameras.size(); ++c) {
      const Camera& cam = rig.cameras[c];
      subject->render(c, mask, opt.images ? &part_labels : nullptr, opt.images ? &shade : nullptr);
      NoiseHints hints;
      for (Joint j :
           {Joint::LElbow, Joint::RElbow, Joint::LWrist, Joint::RWrist, Joint::LKnee, Joint::RKnee})
        if (auto p = cam.project(pose[j]))
          hints.limb_points.emplace_back(static_cast<float>(p->x()), static_cast<float>(p->y()));
      for (Joint j : {Joint::LAnkle, Joint::RAnkle})
        if (auto p = cam.project({pose[j].x(), pose[j].y(), 0.0}))
          hints.feet.emplace_back(static_cast<float>(p->x()), static_cast<float>(p->y()));
      const double dist = (cam.toCamera(pose[Joint::Pelvis])).z();
      hints.scale_px = static_cast<float>(cam.K(0, 0) * 0.1 / std::max(dist, 0.5));
      if (opt.images) {
        cv::Mat img = scene.compose(c, f, mask, part_labels, shade, lamp_mask, pose[Joint::Pelvis],
                                    image_rng);
        applyImageNoise(noise, img, mask, hints, image_rng);
        writeImageFile(
            (fs::path(opt.out) / cam.name / "image" / frameFileName(f, "." + opt.image_format))
                .string(),
            img);
      }
      if (!applyNoise(noise, mask, hints, static_cast<int>(c) == chunk_camera, rng)) {
        ++summary.camera_frames_dropped;
        continue;
      }
      writeImageFile((fs::path(opt.out) / cam.name / "silhouette" / frameFileName(f)).string(),
                     mask);
    }
    truth.write(f, pose);
    ++summary.frames;
    if (progress) progress(f + 1, frame_count);
  }
  truth.close();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace voxcap

#pragma once
// `voxcap synth`: a multi-view dataset (../shared/spec/dataset-format.md) with exact ground truth,
// from a motion (built-in or BVH), a body, a rig and a noise preset.

#include <functional>
#include <string>

#include "voxcap/core/camera.h"
#include "voxcap/motion/motion.h"

namespace voxcap {

struct SynthOptions {
  std::string motion = "builtin:combo";  // builtin:<name> or a .bvh path
  std::string body = "procedural";       // procedural[:height=H,build=B]
  std::string rig = "he4";               // preset name or rig.yaml path
  std::string noise = "clean";           // clean | noisy | hard
  int frames = 300;                      // 0: the whole BVH clip
  unsigned seed = 1;
  double fps = 0;               // 0: the rig's rate (60 for the presets)
  bool images = false;          // also colour frames and background.png
  std::string scene = "plain";  // their look: plain | room[:...] (scene.h)
  std::string image_format =
      "png";                // their files: png (lossless) or jpg (quality 95, as a camera's)
  std::string body_assets;  // MakeHuman folder (for the makehuman body)
  std::string out;
};

struct SynthSummary {
  int frames = 0;
  int cameras = 0;
  int camera_frames_dropped = 0;
  double seconds = 0.0;
};

// The motion an options struct asks for, placed in the capture area (BVH clips are centred on the
// origin and put on the floor).
Motion loadSynthMotion(const SynthOptions& options, double fps, double height);

// The shift that centres a path of poses on the origin (pelvis, horizontally) and stands the lower
// ankle at `ankle_height` above the floor in all but the 2% highest-footed frames (jumps stay
// jumps).
Eigen::Vector3d floorAndCentreShift(const std::vector<Skeleton>& poses, double ankle_height);

SynthSummary generateDataset(const SynthOptions& options,
                             const std::function<void(int done, int total)>& progress = {});

}  // namespace voxcap

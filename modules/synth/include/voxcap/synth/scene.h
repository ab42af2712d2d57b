#pragma once
// The look of a generated dataset's colour frames (`voxcap synth --images --scene ...`).
//
// "plain": a colour gradient with floor tiles behind a subject in saturated clothes.
// "room": a textured room (tiled floor, panelled walls with posters) seen by each camera through
// the room's own geometry; the subject's skin tone and clothes drawn per seed, or fixed, with the
// shirt's colour close to the wall's when asked; one lamp whose soft shadow of the subject falls on
// the floor and the walls; a white balance per camera, exposure that drifts over the frames and
// sensor noise. background.png is the empty room as each camera sees it, without noise or drift.

#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <string>

#include "voxcap/core/camera.h"

namespace voxcap {

struct SceneOptions {
  bool room = false;
  double skin = -1;             // 0 (light) .. 1 (dark); negative: drawn from the seed
  std::string clothes = "any";  // any (drawn), dark, wall (the shirt close to the wall's colour),
                                // bright
  bool shadow = true;           // the lamp's cast shadow (room only)
  double noise = 3.0;           // sensor noise, grey levels (room only)
  double drift = 0.06;          // exposure drift, the gain's amplitude (room only)
};

// "plain" or "room[:skin=S,clothes=C,shadow=0|1,noise=N,drift=D]"; throws voxcap::Error naming the
// valid looks and keys.
SceneOptions parseScene(const std::string& spec);

class Scene {
 public:
  // The scene for `rig`'s cameras, its colours drawn from `seed`.
  Scene(const SceneOptions& options, const Rig& rig, unsigned seed);
  ~Scene();

  // The lamp as a camera looking at the capture area: render the subject into it for the shadow
  // (room scenes with a shadow only; see needsLampView).
  bool needsLampView() const;
  const Camera& lamp() const;

  // The empty scene as camera c sees it (background.png).
  const cv::Mat& background(std::size_t c) const;

  // Frame `frame` of camera c: the subject (its mask, part labels and shade from the renderer)
  // over the background; the lamp's view of the subject (`lamp_mask`, empty without one) casts
  // its shadow on the room points behind `subject_centre`; then white balance, exposure and noise
  // from `rng`.
  cv::Mat compose(std::size_t c, int frame, const cv::Mat& mask, const cv::Mat& part_labels,
                  const cv::Mat& shade, const cv::Mat& lamp_mask,
                  const Eigen::Vector3d& subject_centre, std::mt19937& rng) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxcap

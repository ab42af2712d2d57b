#pragma once
// The synthetic subject of a generated dataset: a body driven by a motion, posed frame by frame and
// rendered into each camera. Two bodies: the procedural ellipsoids and the MakeHuman mesh.

#include <memory>
#include <opencv2/core.hpp>

#include "voxcap/core/camera.h"
#include "voxcap/core/skeleton.h"
#include "voxcap/synth/generator.h"

namespace voxcap {

class SynthSubject {
 public:
  virtual ~SynthSubject() = default;
  virtual int frameCount() const = 0;
  virtual double height() const = 0;  // metres, for the rig's subject_height
  // Poses the body for a frame and returns its ground-truth joints.
  virtual Skeleton pose(int frame) = 0;
  // Renders the posed body into camera c of the rig the subject was made for.
  virtual void render(std::size_t c, cv::Mat& mask, cv::Mat* labels, cv::Mat* shade) = 0;
};

// The subject asked for by options.body ("procedural[:...]" or "makehuman[:...]"); throws
// voxcap::Error naming the valid bodies and options.
std::unique_ptr<SynthSubject> makeSubject(const SynthOptions& options, const Rig& rig);

}  // namespace voxcap

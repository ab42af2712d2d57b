#pragma once
// What every stage that makes silhouette sets does with its cameras, and its two options:
//   dark_fraction - leave out a camera gone dark: an all-empty mask, or next to empty, while at
//   least
//                   two other cameras see the subject (carving with it would remove the whole
//                   subject); logged when a camera goes dark and when it comes back
//   min_cameras   - fail the frame when fewer cameras than this are left

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "voxcap/core/camera.h"
#include "voxcap/pipeline/options.h"
#include "voxcap/pipeline/payload.h"

namespace voxcap {

class CameraGate {
 public:
  void declareOptions(Options& options);
  // The option at fault and what is wrong with it, if one is.
  std::optional<std::pair<std::string, std::string>> problem() const;
  // Before the first frame; `stage` names who logs.
  void prepare(const Rig& rig, std::string stage);
  // Releases the masks of dark cameras in `set`; throws voxcap::Error when under min_cameras
  // remain.
  void apply(SilhouetteSet& set);

 private:
  int min_cameras_ = 1;
  double fraction_ = 0.05;
  std::vector<std::string> names_;
  std::string stage_;
  std::vector<bool> dark_;
};

}  // namespace voxcap

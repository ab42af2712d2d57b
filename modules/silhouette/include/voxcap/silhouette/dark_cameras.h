#pragma once
// Leaves out a camera gone dark: an all-empty mask, or next to empty, while at least two other
// cameras see the subject. Carving with it would remove the whole subject. Logs when a camera goes
// dark and when it comes back. Shared by every stage that makes silhouette sets.

#include <string>
#include <vector>

#include "voxcap/pipeline/payload.h"

namespace voxcap {

class DarkCameraFilter {
 public:
  // `fraction`: a camera is dark under this fraction of the median foreground of the cameras that
  // see the subject (0: never). `names`: per camera, for the log; `stage`: who logs.
  void reset(double fraction, std::vector<std::string> names, std::string stage);
  // Releases the masks of dark cameras in `set`.
  void apply(SilhouetteSet& set);

 private:
  double fraction_ = 0.05;
  std::vector<std::string> names_;
  std::string stage_;
  std::vector<bool> dark_;
};

}  // namespace voxcap

#include "voxcap/synth/rig_presets.h"

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>

#include "voxcap/core/error.h"
#include "voxcap/io/rig_io.h"

namespace voxcap {

const std::vector<std::string>& rigPresetNames() {
  static const std::vector<std::string> names = {"he4", "ring8", "tri3"};
  return names;
}

namespace {

Rig ring(int n, double radius, double focal, double angle0, bool two_heights) {
  Rig rig;
  rig.fps = 60;
  for (int i = 0; i < n; ++i) {
    const double a = angle0 + 2 * M_PI * i / n;
    const double z = two_heights ? (i % 2 ? 2.6 : 1.5) : 2.3;
    Camera cam =
        Camera::lookAt("C" + std::to_string(i + 1), {radius * std::cos(a), radius * std::sin(a), z},
                       {0, 0, 0.95}, focal, 656, 490);
    if (i % 2 == 1) cam.dist = {-0.18, 0.08, 0.0006, -0.0004, 0.0};
    // A little decentring of the principal point, as real cameras have.
    cam.K(0, 2) += 3.5 * ((i % 3) - 1);
    cam.K(1, 2) -= 2.5 * ((i % 2) * 2 - 1);
    rig.cameras.push_back(cam);
  }
  rig.volume = Box3d{{-1.6, -1.6, 0.0}, {1.6, 1.6, 2.2}};
  return rig;
}

}  // namespace

Rig rigPreset(const std::string& name) {
  if (name == "he4") return ring(4, 4.6, 540, M_PI / 4, false);
  if (name == "ring8") return ring(8, 4.6, 540, M_PI / 8, true);
  if (name == "tri3") return ring(3, 4.6, 540, M_PI / 2, false);
  if (std::filesystem::exists(name)) return readRig(name);
  std::string valid;
  for (const std::string& n : rigPresetNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw Error("unknown rig '" + name + "': not a preset (" + valid + ") nor an existing rig.yaml");
}

}  // namespace voxcap

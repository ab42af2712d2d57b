#include "voxcap/exports/trc_export.h"

#include <cstdio>

#include "voxcap/io/atomic_file.h"

namespace voxcap {

std::string trcText(const PoseTrack& track, const std::string& file_name) {
  const std::size_t n = track.frames.size();
  char buf[256];
  std::string out = "PathFileType\t4\t(X/Y/Z)\t" + file_name + "\n";
  out +=
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNu"
      "mFrames\n";
  std::snprintf(buf, sizeof(buf), "%g\t%g\t%zu\t%d\tmm\t%g\t%d\t%zu\n", track.fps, track.fps, n,
                kNumJoints, track.fps, n ? track.frames.front().frame + 1 : 1, n);
  out += buf;
  std::string names = "Frame#\tTime", axes = "\t";
  for (int j = 0; j < kNumJoints; ++j) {
    names += std::string("\t") + jointName(static_cast<Joint>(j)) + "\t\t";
    axes += "\tX" + std::to_string(j + 1) + "\tY" + std::to_string(j + 1) + "\tZ" +
            std::to_string(j + 1);
  }
  out += names + "\n" + axes + "\n\n";
  for (const PoseRecord& r : track.frames) {
    std::snprintf(buf, sizeof(buf), "%d\t%.5f", r.frame + 1, r.frame / track.fps);
    out += buf;
    for (int j = 0; j < kNumJoints; ++j) {
      if (!r.pose.valid[j]) {
        out += "\t\t\t";
        continue;
      }
      // OpenSim is Y up: (x, y, z)_world -> (x, z, -y), in millimetres.
      const Eigen::Vector3d& p = r.pose.position[j];
      std::snprintf(buf, sizeof(buf), "\t%.3f\t%.3f\t%.3f", 1000 * p.x(), 1000 * p.z(),
                    -1000 * p.y());
      out += buf;
    }
    out += "\n";
  }
  return out;
}

void writeTrc(const std::string& path, const PoseTrack& track) {
  const std::size_t slash = path.find_last_of('/');
  writeTextFile(path, trcText(track, slash == std::string::npos ? path : path.substr(slash + 1)));
}

}  // namespace voxcap

#include "voxcap/exports/poses_json.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"

using nlohmann::json;
using ordered = nlohmann::ordered_json;

namespace voxcap {

std::string posesJsonText(const PoseTrack& track) {
  ordered j;
  j["fps"] = track.fps;
  j["units"] = "m";
  j["up"] = "z";
  j["joints"] = ordered::array();
  for (int k = 0; k < kNumJoints; ++k) j["joints"].push_back(jointName(static_cast<Joint>(k)));
  j["frames"] = ordered::array();
  for (const PoseRecord& r : track.frames) {
    ordered f;
    f["frame"] = r.frame;
    f["time_s"] = r.frame / track.fps;
    f["fitness"] = r.fitness;
    f["reinitialised"] = r.reinitialised;
    ordered joints = ordered::object();
    for (int k = 0; k < kNumJoints; ++k) {
      const Eigen::Vector3d& p = r.pose.position[k];
      joints[jointName(static_cast<Joint>(k))] =
          r.pose.valid[k] ? ordered::array({p.x(), p.y(), p.z()}) : ordered(nullptr);
    }
    f["joints"] = joints;
    j["frames"].push_back(f);
  }
  return j.dump(1) + "\n";
}

void writePosesJson(const std::string& path, const PoseTrack& track) {
  writeTextFile(path, posesJsonText(track));
}

PoseTrack readPosesJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw fileError(path, "cannot be opened");
  PoseTrack track;
  try {
    const json j = json::parse(in);
    track.fps = j.at("fps").get<double>();
    for (const json& f : j.at("frames")) {
      PoseRecord r;
      r.frame = f.at("frame").get<int>();
      r.fitness = f.value("fitness", 0.0);
      r.reinitialised = f.value("reinitialised", false);
      for (auto it = f.at("joints").begin(); it != f.at("joints").end(); ++it) {
        const auto joint = jointFromName(it.key());
        if (!joint)
          throw fileError(
              path, "frame " + std::to_string(r.frame) + ": unknown joint '" + it.key() + "'");
        if (it.value().is_null()) continue;
        const auto& v = it.value();
        r.pose.set(*joint, {v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()});
      }
      track.frames.push_back(std::move(r));
    }
  } catch (const json::exception& e) {
    throw fileError(path, std::string("is not a voxcap poses.json: ") + e.what());
  }
  return track;
}

}  // namespace voxcap

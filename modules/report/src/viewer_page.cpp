#include "voxcap/report/viewer_page.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "voxcap/io/atomic_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace voxcap {
namespace detail {
extern const char* const kViewerJs;
}

namespace {

// How far the drawn frusta reach from each camera centre, metres.
constexpr double kFrustumDepth = 0.4;
// The three.js revision viewer.js is written against (Debian 12's libjs-three).
constexpr const char* kThreeRevision = "111";

// three.js's MIT licence, written beside the copies (docs/third-party.md).
constexpr const char* kThreeLicence =
    R"(three.js r111 (three.min.js, OrbitControls.js), as Debian 12's
libjs-three 111+dfsg1-3 ships it. Copyright 2010-2017 three.js authors. MIT licence:

Permission is hereby granted, free of charge, to any person obtaining a copy of this software and
associated documentation files (the "Software"), to deal in the Software without restriction,
including without limitation the rights to use, copy, modify, merge, publish, distribute,
sublicense, and/or sell copies of the Software, and to permit persons to whom the Software is
furnished to do so, subject to the following conditions:

The above copyright notice and this permission notice shall be included in all copies or
substantial portions of the Software.

THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED, INCLUDING BUT
NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY, FITNESS FOR A PARTICULAR PURPOSE AND
NONINFRINGEMENT. IN NO EVENT SHALL THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM,
DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM,
OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE SOFTWARE.
)";

// As joints.csv writes them: six decimals.
double csvRounded(double v) { return std::round(v * 1e6) / 1e6; }

json poseJson(const Skeleton& pose) {
  if (pose.empty()) return nullptr;
  json out = json::array();
  for (int j = 0; j < kNumJoints; ++j)
    for (int a = 0; a < 3; ++a)
      out.push_back(pose.valid[j] ? json(csvRounded(pose.position[j][a])) : json(nullptr));
  return out;
}

std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned v = bytes[i] << 16 | (i + 1 < bytes.size() ? bytes[i + 1] << 8 : 0) |
                       (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += table[v >> 18 & 63];
    out += table[v >> 12 & 63];
    out += i + 1 < bytes.size() ? table[v >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? table[v & 63] : '=';
  }
  return out;
}

// Little-endian int16 millimetres; points beyond +-32.767 m are left out.
std::string hullBase64(const FrameHull& hull) {
  std::vector<unsigned char> bytes;
  bytes.reserve(hull.points.size() * 6);
  for (const Eigen::Vector3f& p : hull.points) {
    const Eigen::Vector3f mm = (p * 1000.0f).array().round();
    if ((mm.array().abs() > 32767.0f).any()) continue;
    for (int a = 0; a < 3; ++a) {
      const auto v = static_cast<std::uint16_t>(static_cast<std::int16_t>(mm[a]));
      bytes.push_back(v & 0xFF);
      bytes.push_back(v >> 8);
    }
  }
  return base64(bytes);
}

json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json camerasJson(const Rig& rig) {
  json out = json::array();
  for (const Camera& c : rig.cameras) {
    json corners = json::array();
    const double w = c.width - 0.5, h = c.height - 0.5;
    for (const Eigen::Vector2d& px : {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(w, -0.5),
                                      Eigen::Vector2d(w, h), Eigen::Vector2d(-0.5, h)}) {
      const Ray r = c.ray(px);
      // The corner at depth kFrustumDepth along the optical axis.
      const Eigen::Vector3d axis = c.cam_from_world.rotation.transpose().col(2);
      corners.push_back(vec(r.origin + r.direction * (kFrustumDepth / r.direction.dot(axis))));
    }
    out.push_back({{"name", c.name}, {"centre", vec(c.centre())}, {"corners", corners}});
  }
  return out;
}

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

std::string viewerDataJs(const ViewerInputs& in) {
  json d;
  d["fps"] = in.poses && in.poses->fps > 0 ? in.poses->fps : 60.0;
  json names = json::array(), bones = json::array();
  for (int j = 0; j < kNumJoints; ++j) {
    names.push_back(jointName(static_cast<Joint>(j)));
    const int parent = idx(jointParent(static_cast<Joint>(j)));
    if (parent != j) bones.push_back({parent, j});
  }
  d["joint_names"] = names;
  d["bones"] = bones;
  std::map<int, const Skeleton*> truth;
  for (const PoseRow& r : in.truth) truth[r.frame] = &r.pose;
  std::map<int, double> error;
  if (in.eval)
    for (const FrameError& e : in.eval->frames)
      if (!e.missing && std::isfinite(e.mean_mm)) error[e.frame] = e.mean_mm;
  json frames = json::array(), poses = json::array(), truths = json::array(),
       errors = json::array();
  if (in.poses)
    for (const PoseRecord& r : in.poses->frames) {
      frames.push_back(r.frame);
      poses.push_back(poseJson(r.pose));
      const auto t = truth.find(r.frame);
      truths.push_back(t == truth.end() ? json(nullptr) : poseJson(*t->second));
      const auto e = error.find(r.frame);
      errors.push_back(e == error.end() ? json(nullptr) : json(std::round(e->second * 10) / 10));
    }
  d["frames"] = frames;
  d["poses"] = poses;
  d["truth"] = truth.empty() ? json(nullptr) : truths;
  d["error_mm"] = in.eval ? errors : json(nullptr);
  json hull_frames = json::array(), hull_points = json::array(), hull_sizes = json::array();
  if (in.hulls)
    for (const FrameHull& h : *in.hulls) {
      hull_frames.push_back(h.frame);
      hull_points.push_back(hullBase64(h));
      hull_sizes.push_back(h.point_size);
    }
  d["hulls"] = {{"frames", hull_frames}, {"points", hull_points}, {"point_size", hull_sizes}};
  d["cameras"] = in.rig ? camerasJson(*in.rig) : json::array();
  return "window.VOXCAP_VIEWER = " + d.dump() + ";\n";
}

std::string threeJsDir() {
  if (const char* env = std::getenv("VOXCAP_THREE_DIR"); env && *env) return env;
  return VOXCAP_THREE_DIR;
}

std::string writeViewer(const std::string& out_dir, const ViewerInputs& in) {
  const fs::path three = threeJsDir();
  const fs::path lib = three / "three.min.js";
  const fs::path orbit = three / "examples/js/controls/OrbitControls.js";
  for (const fs::path& p : {lib, orbit})
    if (!isFile(p))
      return p.string() + " not found: the 3D view needs three.js r" + kThreeRevision +
             " (Debian: apt install libjs-three; or set VOXCAP_THREE_DIR)";
  const fs::path dir = fs::path(out_dir) / "viewer";
  fs::create_directories(dir);
  for (const fs::path& p : {lib, orbit})
    fs::copy_file(p, dir / p.filename(), fs::copy_options::overwrite_existing);
  writeTextFile((dir / "THREE-LICENSE.txt").string(), kThreeLicence);
  writeTextFile((dir / "viewer.js").string(), detail::kViewerJs);
  writeTextFile((dir / "data.js").string(), viewerDataJs(in));
  return "";
}

std::string viewerHtml() {
  return R"(<div id="voxcap-viewer"></div>
<p class="viewer-help">Drag to orbit, right-drag to pan, scroll to zoom. Orange: the estimate;
green: the ground truth; blue: the carved voxels (thinned); grey: the cameras.</p>
<script src="viewer/three.min.js"></script>
<script src="viewer/OrbitControls.js"></script>
<script src="viewer/data.js"></script>
<script src="viewer/viewer.js"></script>
)";
}

}  // namespace voxcap

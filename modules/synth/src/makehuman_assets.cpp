// Loading the MakeHuman assets: base.obj, the macro targets, rig.cmu_mb.json, weights.cmu_mb.json
// and basemesh_vertex_groups.json (formats in ../shared/data/README.md).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "voxcap/core/error.h"
#include "voxcap/synth/makehuman.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace voxcap {
namespace {

// Asset coordinates (Y up, decimetres) to world (Z up, metres): (x, y, z) -> 0.1 (x, -z, y).
Eigen::Vector3d assetToWorld(double x, double y, double z) {
  return 0.1 * Eigen::Vector3d(x, -z, y);
}

json readJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in)
    throw fileError(path.string(), "cannot be opened (is --body-assets the MakeHuman folder?)");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw fileError(path.string(), std::string("is not valid JSON: ") + e.what());
  }
}

struct Obj {
  std::vector<Eigen::Vector3d> vertices;  // asset coordinates
  std::vector<std::vector<int>> faces;    // 0-based vertex indices
};

Obj readObj(const fs::path& path) {
  std::ifstream in(path);
  if (!in)
    throw fileError(path.string(), "cannot be opened (is --body-assets the MakeHuman folder?)");
  Obj obj;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.size() < 2) continue;
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") {
      double x, y, z;
      if (!(ss >> x >> y >> z))
        throw fileError(path.string(), "line " + std::to_string(line_no) + ": bad vertex");
      obj.vertices.emplace_back(x, y, z);
    } else if (tag == "f") {
      std::vector<int> face;
      std::string item;
      while (ss >> item) {
        const int v = std::atoi(item.c_str());
        if (v < 1 || v > static_cast<int>(obj.vertices.size()))
          throw fileError(path.string(), "line " + std::to_string(line_no) + ": face index " +
                                             item + " out of range");
        face.push_back(v - 1);
      }
      if (face.size() < 3)
        throw fileError(path.string(),
                        "line " + std::to_string(line_no) + ": face with under 3 vertices");
      obj.faces.push_back(std::move(face));
    }
  }
  if (obj.vertices.empty()) throw fileError(path.string(), "has no vertices");
  return obj;
}

// Adds w * (the offsets of a .target file) to the vertices.
void applyTarget(const fs::path& path, double w, std::vector<Eigen::Vector3d>& vertices) {
  std::ifstream in(path);
  if (!in) throw fileError(path.string(), "cannot be opened (a body-shape target is missing)");
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    int v;
    double dx, dy, dz;
    if (!(ss >> v >> dx >> dy >> dz) || v < 0 || v >= static_cast<int>(vertices.size()))
      throw fileError(path.string(), "line " + std::to_string(line_no) +
                                         ": expected 'vertex dx dy dz' with a valid vertex");
    vertices[v] += w * Eigen::Vector3d(dx, dy, dz);
  }
}

// The macro-target mix of a shape. Only the young adult targets are shared, and no "corner" mixes
// (e.g. min muscle with max weight), so muscle and weight are applied one at a time on top of the
// average body of each gender: v = base + sum_g w_g (race_g + avg_g + m * minmuscle_g + wt *
// weight_g).
std::vector<std::pair<std::string, double>> targetMix(const MakeHumanShape& s) {
  std::vector<std::pair<std::string, double>> mix;
  for (const auto& [gender, wg] :
       {std::pair<std::string, double>{"female", 1.0 - s.gender}, {"male", s.gender}}) {
    if (wg <= 0) continue;
    mix.emplace_back("caucasian-" + gender + "-young", wg);
    const std::string stem = "universal-" + gender + "-young-";
    mix.emplace_back(stem + "averagemuscle-averageweight", wg);
    if (s.muscle < 0.5)
      mix.emplace_back(stem + "minmuscle-averageweight", wg * (0.5 - s.muscle) / 0.5);
    if (s.weight < 0.5)
      mix.emplace_back(stem + "averagemuscle-minweight", wg * (0.5 - s.weight) / 0.5);
    if (s.weight > 0.5)
      mix.emplace_back(stem + "averagemuscle-maxweight", wg * (s.weight - 0.5) / 0.5);
  }
  return mix;
}

// Vertex ranges of a named group from basemesh_vertex_groups.json.
std::vector<int> groupVertices(const json& groups, const std::string& name,
                               const std::string& file) {
  if (!groups.contains(name)) throw fileError(file, "has no vertex group '" + name + "'");
  std::vector<int> out;
  for (const auto& range : groups[name]) {
    const int a = range.at(0).get<int>(), b = range.at(1).get<int>();
    for (int v = a; v <= b; ++v) out.push_back(v);
  }
  return out;
}

BodyPart partOfBone(const std::string& name) {
  static const std::map<std::string, BodyPart> parts = {
      {"Head", BodyPart::Head},
      {"Neck", BodyPart::Head},
      {"Neck1", BodyPart::Head},
      {"LeftArm", BodyPart::LUpperArm},
      {"RightArm", BodyPart::RUpperArm},
      {"LeftForeArm", BodyPart::LLowerArm},
      {"RightForeArm", BodyPart::RLowerArm},
      {"LeftUpLeg", BodyPart::LUpperLeg},
      {"RightUpLeg", BodyPart::RUpperLeg},
      {"LeftLeg", BodyPart::LLowerLeg},
      {"RightLeg", BodyPart::RLowerLeg},
      {"LeftFoot", BodyPart::LLowerLeg},
      {"RightFoot", BodyPart::RLowerLeg},
      {"LeftToeBase", BodyPart::LLowerLeg},
      {"RightToeBase", BodyPart::RLowerLeg},
  };
  if (auto it = parts.find(name); it != parts.end()) return it->second;
  // Hands, fingers and thumbs go with the forearm (the tracker's lower-arm cylinder reaches the
  // hand).
  const bool hand = name.find("Hand") != std::string::npos ||
                    name.find("Finger") != std::string::npos ||
                    name.find("Thumb") != std::string::npos;
  if (hand) return name[0] == 'L' ? BodyPart::LLowerArm : BodyPart::RLowerArm;
  return BodyPart::Torso;  // hips, spine, clavicles
}

}  // namespace

MakeHumanShape parseMakeHumanShape(const std::string& text) {
  MakeHumanShape s;
  std::stringstream ss(text);
  std::string item;
  const std::string valid = "gender=0..1, weight=0..1, muscle=0..0.5, height=1.2..2.2";
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : item.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (eq == std::string::npos || value.empty() || end != value.c_str() + value.size())
      throw Error("makehuman body option '" + item + "' must be key=number (" + valid + ")");
    auto in = [&](double lo, double hi) {
      if (v < lo || v > hi)
        throw Error("makehuman body option '" + item + "' out of range (" + valid + ")");
      return v;
    };
    if (key == "gender")
      s.gender = in(0, 1);
    else if (key == "weight")
      s.weight = in(0, 1);
    else if (key == "muscle")
      s.muscle = in(0, 0.5);
    else if (key == "height")
      s.height = in(1.2, 2.2);
    else
      throw Error("unknown makehuman body option '" + key + "' (valid: " + valid + ")");
  }
  return s;
}

int MakeHumanBody::boneIndex(const std::string& name) const {
  for (std::size_t i = 0; i < bones.size(); ++i)
    if (bones[i].name == name) return static_cast<int>(i);
  return -1;
}

double MakeHumanBody::height() const {
  double lo = 1e9, hi = -1e9;
  for (const Eigen::Vector3d& v : rest_vertices) lo = std::min(lo, v.z()), hi = std::max(hi, v.z());
  return hi - lo;
}

std::string defaultMakeHumanAssets() {
  fs::path dir = fs::current_path();
  for (int up = 0; up < 4 && !dir.empty(); ++up, dir = dir.parent_path()) {
    const fs::path candidate = dir / ".." / "shared" / "data" / "body";
    if (fs::exists(candidate / "base.obj")) return fs::weakly_canonical(candidate).string();
    if (dir == dir.parent_path()) break;
  }
  return "";
}

MakeHumanBody loadMakeHuman(const std::string& asset_dir, const MakeHumanShape& shape) {
  if (asset_dir.empty())
    throw Error(
        "no MakeHuman assets: pass --body-assets DIR (the folder with base.obj, rig.cmu_mb.json, "
        "weights.cmu_mb.json), e.g. ../shared/data/body");
  const fs::path dir(asset_dir);
  Obj obj = readObj(dir / "base.obj");
  for (const auto& [name, w] : targetMix(shape))
    applyTarget(dir / "targets" / (name + ".target"), w, obj.vertices);

  const std::string groups_file = (dir / "basemesh_vertex_groups.json").string();
  const json groups = readJson(groups_file);
  const std::vector<int> skin = groupVertices(groups, "body", groups_file);
  const int n_skin = skin.back() + 1;
  if (skin.front() != 0 || static_cast<int>(skin.size()) != n_skin ||
      n_skin > static_cast<int>(obj.vertices.size()))
    throw fileError(groups_file, "group 'body' must be the vertices 0..N-1 of base.obj");

  MakeHumanBody body;
  std::vector<Eigen::Vector3d> world(obj.vertices.size());
  for (std::size_t i = 0; i < obj.vertices.size(); ++i)
    world[i] = assetToWorld(obj.vertices[i].x(), obj.vertices[i].y(), obj.vertices[i].z());
  body.rest_vertices.assign(world.begin(), world.begin() + n_skin);
  for (const auto& f : obj.faces) {
    if (std::any_of(f.begin(), f.end(), [&](int v) { return v >= n_skin; })) continue;
    for (std::size_t k = 1; k + 1 < f.size(); ++k) body.triangles.push_back({f[0], f[k], f[k + 1]});
  }

  // The rig: bone ends at joint-cube centres or vertex means of the shaped mesh.
  const std::string rig_file = (dir / "rig.cmu_mb.json").string();
  const json rig = readJson(rig_file);
  auto end = [&](const json& e, const std::string& bone) -> Eigen::Vector3d {
    std::vector<int> verts;
    if (e.contains("cube_name"))
      verts = groupVertices(groups, e["cube_name"].get<std::string>(), groups_file);
    else if (e.contains("vertex_indices"))
      verts = e["vertex_indices"].get<std::vector<int>>();
    if (verts.empty()) {
      const auto p = e.at("default_position");  // Blender coordinates are already Z up, metres
      return {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()};
    }
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int v : verts) {
      if (v < 0 || v >= static_cast<int>(world.size()))
        throw fileError(rig_file, "bone " + bone + ": vertex out of range");
      sum += world[v];
    }
    return sum / static_cast<double>(verts.size());
  };
  try {
    // Parents before children: repeatedly take the bones whose parent is already placed.
    std::vector<std::string> pending;
    for (auto it = rig.begin(); it != rig.end(); ++it) pending.push_back(it.key());
    while (!pending.empty()) {
      const std::size_t before = pending.size();
      for (auto it = pending.begin(); it != pending.end();) {
        const json& b = rig[*it];
        const std::string parent = b.value("parent", "");
        const int p = parent.empty() ? -1 : body.boneIndex(parent);
        if (!parent.empty() && p < 0) {
          ++it;
          continue;
        }
        body.bones.push_back(
            {*it, p, end(b.at("head"), *it), end(b.at("tail"), *it), partOfBone(*it)});
        it = pending.erase(it);
      }
      if (pending.size() == before)
        throw fileError(rig_file, "bone '" + pending.front() + "' has an unknown parent");
    }
  } catch (const json::exception& e) {
    throw fileError(rig_file, std::string("unexpected layout: ") + e.what());
  }

  if (body.bones.empty() || body.bones[0].parent != -1 ||
      std::count_if(body.bones.begin(), body.bones.end(),
                    [](const RigBone& b) { return b.parent < 0; }) != 1)
    throw fileError(rig_file, "must have exactly one root bone");

  // Skin weights, normalised per vertex; a vertex without weights follows the nearest bone head.
  const std::string weights_file = (dir / "weights.cmu_mb.json").string();
  const json weights = readJson(weights_file);
  body.influences.assign(n_skin, {});
  try {
    for (auto it = weights.at("weights").begin(); it != weights.at("weights").end(); ++it) {
      const int b = body.boneIndex(it.key());
      if (b < 0)
        throw fileError(weights_file,
                        "weights for bone '" + it.key() + "', which the rig does not have");
      for (const auto& vw : it.value()) {
        const int v = vw.at(0).get<int>();
        const float w = vw.at(1).get<float>();
        if (v >= 0 && v < n_skin && w > 0) body.influences[v].push_back({b, w});
      }
    }
  } catch (const json::exception& e) {
    throw fileError(weights_file, std::string("unexpected layout: ") + e.what());
  }
  body.vertex_part.resize(n_skin);
  for (int v = 0; v < n_skin; ++v) {
    auto& inf = body.influences[v];
    if (inf.empty()) {
      int best = 0;
      for (std::size_t b = 1; b < body.bones.size(); ++b)
        if ((body.bones[b].head_rest - body.rest_vertices[v]).squaredNorm() <
            (body.bones[best].head_rest - body.rest_vertices[v]).squaredNorm())
          best = static_cast<int>(b);
      inf.push_back({best, 1.0f});
    }
    float sum = 0;
    for (const SkinInfluence& i : inf) sum += i.weight;
    for (SkinInfluence& i : inf) i.weight /= sum;
    const auto top = std::max_element(inf.begin(), inf.end(),
                                      [](auto& a, auto& b) { return a.weight < b.weight; });
    body.vertex_part[v] = body.bones[top->bone].part;
  }

  // The head joint at the eyes' height along the Head bone (the eye joint cubes, helper geometry).
  // The bone runs from the skull's base to the crown; its midpoint lies 4-5 cm above the centre of
  // the head, so it is not used.
  {
    const int h = body.boneIndex("Head");
    if (h < 0) throw fileError(rig_file, "has no Head bone (not the cmu_mb rig?)");
    Eigen::Vector3d eyes = Eigen::Vector3d::Zero();
    int n = 0;
    for (const char* cube : {"joint-l-eye", "joint-r-eye"})
      for (int v : groupVertices(groups, cube, groups_file)) {
        if (v < 0 || v >= static_cast<int>(world.size()))
          throw fileError(groups_file, std::string(cube) + ": vertex out of range");
        eyes += world[v], ++n;
      }
    eyes /= n;
    const RigBone& head = body.bones[h];
    const double span = head.tail_rest.z() - head.head_rest.z();
    if (!(span > 0)) throw fileError(rig_file, "the Head bone does not point up in the rest pose");
    body.head_centre_along = std::clamp((eyes.z() - head.head_rest.z()) / span, 0.0, 1.0);
  }

  // Stand on the floor (z = 0) with the pelvis over the origin, then scale to the asked height.
  double lo = 1e9;
  for (const Eigen::Vector3d& v : body.rest_vertices) lo = std::min(lo, v.z());
  const int lh = body.boneIndex("LeftUpLeg"), rh = body.boneIndex("RightUpLeg");
  if (lh < 0 || rh < 0)
    throw fileError(rig_file, "has no LeftUpLeg/RightUpLeg bones (not the cmu_mb rig?)");
  const Eigen::Vector3d pelvis = 0.5 * (body.bones[lh].head_rest + body.bones[rh].head_rest);
  const Eigen::Vector3d origin(pelvis.x(), pelvis.y(), lo);
  const double scale = shape.height > 0 ? shape.height / body.height() : 1.0;
  auto place = [&](Eigen::Vector3d& p) { p = (p - origin) * scale; };
  for (Eigen::Vector3d& v : body.rest_vertices) place(v);
  for (RigBone& b : body.bones) place(b.head_rest), place(b.tail_rest);
  return body;
}

}  // namespace voxcap

#include "voxcap/motion/bvh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "voxcap/core/error.h"

namespace voxcap {
namespace {

class Tokens {
 public:
  Tokens(const std::string& text, std::string name) : name_(std::move(name)) {
    std::istringstream in(text);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      std::istringstream ls(line);
      std::string tok;
      while (ls >> tok) items_.push_back({tok, n});
    }
  }
  bool done() const { return pos_ >= items_.size(); }
  int line() const {
    return done() ? (items_.empty() ? 1 : items_.back().second) : items_[pos_].second;
  }
  Error error(const std::string& what) const {
    return fileError(name_ + ":" + std::to_string(line()), what);
  }
  const std::string& peek() const {
    if (done()) throw error("unexpected end of file");
    return items_[pos_].first;
  }
  std::string next() {
    const std::string& t = peek();
    ++pos_;
    return t;
  }
  void expect(const std::string& want) {
    if (done() || peek() != want)
      throw error("expected '" + want + "', found '" + (done() ? "end of file" : peek()) + "'");
    ++pos_;
  }
  double number() {
    const std::string t = next();
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end != t.c_str() + t.size() || !std::isfinite(v)) {
      --pos_;
      throw error("'" + t + "' is not a number");
    }
    return v;
  }

 private:
  std::string name_;
  std::vector<std::pair<std::string, int>> items_;
  std::size_t pos_ = 0;
};

BvhChannel parseChannel(Tokens& t) {
  const std::string c = t.next();
  if (c == "Xposition") return BvhChannel::Xposition;
  if (c == "Yposition") return BvhChannel::Yposition;
  if (c == "Zposition") return BvhChannel::Zposition;
  if (c == "Xrotation") return BvhChannel::Xrotation;
  if (c == "Yrotation") return BvhChannel::Yrotation;
  if (c == "Zrotation") return BvhChannel::Zrotation;
  throw Error("unknown channel '" + c + "'");
}

void parseJoint(Tokens& t, BvhClip& clip, int parent) {
  BvhJoint j;
  j.name = t.next();
  j.parent = parent;
  t.expect("{");
  t.expect("OFFSET");
  for (int a = 0; a < 3; ++a) j.offset[a] = t.number();
  if (t.peek() == "CHANNELS") {
    t.next();
    const double n = t.number();
    if (n < 0 || n > 6 || n != std::floor(n)) throw t.error("CHANNELS count must be 0..6");
    for (int i = 0; i < static_cast<int>(n); ++i) {
      try {
        j.channels.push_back(parseChannel(t));
      } catch (const Error& e) {
        throw t.error(e.what());
      }
    }
  }
  j.first_channel = clip.channel_count;
  clip.channel_count += static_cast<int>(j.channels.size());
  const int self = static_cast<int>(clip.joints.size());
  clip.joints.push_back(j);
  while (t.peek() != "}") {
    const std::string kw = t.next();
    if (kw == "JOINT") {
      parseJoint(t, clip, self);
    } else if (kw == "End") {
      t.expect("Site");
      t.expect("{");
      t.expect("OFFSET");
      Eigen::Vector3d e;
      for (int a = 0; a < 3; ++a) e[a] = t.number();
      t.expect("}");
      clip.joints[self].end_site = e;
    } else {
      throw t.error("expected JOINT, End Site or '}', found '" + kw + "'");
    }
  }
  t.expect("}");
}

}  // namespace

int BvhClip::jointIndex(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<Eigen::Isometry3d> BvhClip::globalTransforms(int frame) const {
  const std::vector<double>& v = frames.at(frame);
  std::vector<Eigen::Isometry3d> global(joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const BvhJoint& j = joints[i];
    Eigen::Vector3d translation = j.offset;
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    for (std::size_t c = 0; c < j.channels.size(); ++c) {
      const double value = v[j.first_channel + c];
      switch (j.channels[c]) {
        case BvhChannel::Xposition:
          translation.x() += value;
          break;
        case BvhChannel::Yposition:
          translation.y() += value;
          break;
        case BvhChannel::Zposition:
          translation.z() += value;
          break;
        case BvhChannel::Xrotation:
          rotation = rotation * Eigen::AngleAxisd(value * M_PI / 180, Eigen::Vector3d::UnitX());
          break;
        case BvhChannel::Yrotation:
          rotation = rotation * Eigen::AngleAxisd(value * M_PI / 180, Eigen::Vector3d::UnitY());
          break;
        case BvhChannel::Zrotation:
          rotation = rotation * Eigen::AngleAxisd(value * M_PI / 180, Eigen::Vector3d::UnitZ());
          break;
      }
    }
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.linear() = rotation;
    local.translation() = translation;
    global[i] = j.parent < 0 ? local : global[j.parent] * local;
  }
  return global;
}

void BvhClip::positions(int frame, std::vector<Eigen::Vector3d>& out,
                        std::vector<Eigen::Vector3d>& ends) const {
  const std::vector<Eigen::Isometry3d> global = globalTransforms(frame);
  out.resize(joints.size());
  ends.resize(joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    out[i] = global[i].translation();
    ends[i] = joints[i].end_site ? Eigen::Vector3d(global[i] * *joints[i].end_site) : out[i];
  }
}

BvhClip parseBvh(const std::string& text, const std::string& name) {
  Tokens t(text, name);
  BvhClip clip;
  t.expect("HIERARCHY");
  t.expect("ROOT");
  parseJoint(t, clip, -1);
  if (t.peek() == "ROOT") throw t.error("more than one ROOT is not supported");
  t.expect("MOTION");
  t.expect("Frames:");
  const double n = t.number();
  if (!(n >= 0) || n != std::floor(n) || n > 1e8)
    throw t.error("frame count must be a non-negative integer (at most 10^8)");
  t.expect("Frame");
  t.expect("Time:");
  clip.frame_time = t.number();
  if (!(clip.frame_time > 0)) throw t.error("Frame Time must be positive");
  clip.frames.reserve(
      std::min<std::size_t>(static_cast<std::size_t>(n), 100000));  // not what a corrupt count says
  for (int f = 0; f < static_cast<int>(n); ++f) {
    if (t.done())
      throw t.error("file ends after " + std::to_string(f) + " of " +
                    std::to_string(static_cast<int>(n)) + " frames");
    std::vector<double> values(clip.channel_count);
    for (double& x : values) x = t.number();
    clip.frames.push_back(std::move(values));
  }
  if (!t.done())
    throw t.error(
        "extra values after the last frame (channel count does not match the hierarchy?)");
  return clip;
}

BvhClip readBvh(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fileError(path, "cannot be opened");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseBvh(ss.str(), path);
}

}  // namespace voxcap

#include "voxcap/motion/procedural_motion.h"

#include <algorithm>
#include <Eigen/Geometry>
#include <cmath>

#include "voxcap/core/error.h"

namespace voxcap {

BodyDimensions BodyDimensions::fromHeight(double h) {
  BodyDimensions b;
  b.height = h;
  b.thigh = 0.245 * h;
  b.shank = 0.246 * h;
  b.pelvis_height = 0.039 * h + b.shank + b.thigh + 0.01 * h;
  b.hip_half_width = 0.05 * h;
  b.spine = 0.285 * h;         // pelvis to the base of the neck
  b.neck_to_head = 0.095 * h;  // base of the neck to the head centre
  b.shoulder_half_width = 0.105 * h;
  b.shoulder_drop = 0.015 * h;
  b.upper_arm = 0.186 * h;
  b.forearm = 0.146 * h;
  return b;
}

namespace {

Eigen::Vector3d bend(const Eigen::Vector3d& d, const Eigen::Vector3d& towards, double angle) {
  Eigen::Vector3d b = towards - towards.dot(d) * d;
  if (b.norm() < 1e-9) b = d.unitOrthogonal();
  b.normalize();
  return (std::cos(angle) * d + std::sin(angle) * b).normalized();
}

double deg(double d) { return d * M_PI / 180.0; }
double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

}  // namespace

Skeleton forwardKinematics(const BodyDimensions& b, const KinematicPose& p) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d f(std::cos(p.heading), std::sin(p.heading), 0);
  const Eigen::Vector3d l = up.cross(f);
  // Torso frame: up tilted forward by `lean` and sideways by `side_lean`.
  const Eigen::Vector3d ut =
      (std::cos(p.lean) * up + std::sin(p.lean) * f + std::sin(p.side_lean) * l).normalized();
  const Eigen::Vector3d lt = (l - l.dot(ut) * ut).normalized();
  const Eigen::Vector3d ft = lt.cross(ut);

  Skeleton s;
  s.set(Joint::Pelvis, p.pelvis);
  const Eigen::Vector3d neck = p.pelvis + b.spine * ut;
  s.set(Joint::Neck, neck);
  s.set(Joint::Head, neck + b.neck_to_head * ut + 0.01 * b.height * ft);
  const Joint shoulder[2] = {Joint::LShoulder, Joint::RShoulder},
              elbow[2] = {Joint::LElbow, Joint::RElbow}, wrist[2] = {Joint::LWrist, Joint::RWrist},
              hip[2] = {Joint::LHip, Joint::RHip}, knee[2] = {Joint::LKnee, Joint::RKnee},
              ankle[2] = {Joint::LAnkle, Joint::RAnkle};
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;
    // Arm: abduction raises it sideways (90 deg: horizontal, up to ~170 overhead), flexion
    // forwards.
    const Eigen::Vector3d sh = neck + side * b.shoulder_half_width * lt - b.shoulder_drop * ut;
    const double a = p.shoulder_abd[i], fl = p.shoulder_flex[i];
    const Eigen::Vector3d du = (-std::cos(a) * std::cos(fl) * ut + std::sin(fl) * std::cos(a) * ft +
                                side * std::sin(a) * lt)
                                   .normalized();
    const Eigen::Vector3d el = sh + b.upper_arm * du;
    const Eigen::Vector3d df = bend(du, ft + 0.3 * ut, p.elbow[i]);
    s.set(shoulder[i], sh);
    s.set(elbow[i], el);
    s.set(wrist[i], el + b.forearm * df);
    // Leg: flexion swings the thigh forwards, abduction outwards; the knee bends backwards.
    const Eigen::Vector3d hp = p.pelvis + side * b.hip_half_width * l;
    Eigen::Vector3d dt = std::cos(p.hip_flex[i]) * -up + std::sin(p.hip_flex[i]) * f;
    dt = (std::cos(p.hip_abd[i]) * dt + side * std::sin(p.hip_abd[i]) * l).normalized();
    const Eigen::Vector3d kn = hp + b.thigh * dt;
    const Eigen::Vector3d ds = bend(dt, -f, p.knee[i]);
    s.set(hip[i], hp);
    s.set(knee[i], kn);
    s.set(ankle[i], kn + b.shank * ds);
  }
  return s;
}

namespace {

enum class Kind { Neutral, Walk, Jog, Balance, Gestures };

struct Segment {
  Kind kind;
  double duration;  // seconds
};

// Forward speed (m/s) and gait frequency (cycles/s) of a kind.
double speedOf(Kind k) { return k == Kind::Walk ? 1.2 : k == Kind::Jog ? 2.0 : 0.0; }
double gaitHz(Kind k) { return k == Kind::Walk ? 0.95 : k == Kind::Jog ? 1.45 : 0.0; }

KinematicPose neutral(const BodyDimensions& b) {
  KinematicPose p;
  p.pelvis.z() = b.pelvis_height * 0.995;
  for (int i = 0; i < 2; ++i) {
    p.hip_abd[i] = deg(5);
    p.knee[i] = deg(3);
    p.shoulder_abd[i] = deg(28);
    p.elbow[i] = deg(12);
  }
  return p;
}

// Joint angles of a kind at gait phase `phase` (radians) or local time `t` (s) within its segment.
KinematicPose anglesOf(Kind k, double phase, double t, double duration, const BodyDimensions& b) {
  KinematicPose p = neutral(b);
  switch (k) {
    case Kind::Neutral:
      break;
    case Kind::Walk:
    case Kind::Jog: {
      const bool jog = k == Kind::Jog;
      const double hip_amp = deg(jog ? 34 : 22), knee_peak = deg(jog ? 95 : 60),
                   arm_amp = deg(jog ? 30 : 16);
      for (int i = 0; i < 2; ++i) {
        const double ph = phase + (i == 0 ? 0.0 : M_PI);
        p.hip_flex[i] = deg(jog ? 8 : 4) + hip_amp * std::sin(ph);
        p.hip_abd[i] = deg(3);
        const double swing = std::max(0.0, std::sin(ph + 1.1));
        p.knee[i] = deg(jog ? 20 : 6) + knee_peak * swing * swing;
        p.shoulder_flex[i] = -arm_amp * std::sin(ph);
        p.shoulder_abd[i] = deg(jog ? 18 : 14);
        p.elbow[i] = deg(jog ? 85 : 18) + deg(jog ? 10 : 10) * std::sin(ph);
      }
      p.lean = deg(jog ? 9 : 3);
      p.pelvis.z() =
          b.pelvis_height * (jog ? 0.96 : 0.985) + (jog ? 0.035 : 0.015) * std::cos(2 * phase);
      break;
    }
    case Kind::Balance: {
      // First half on the left leg (right leg raised), second half on the right.
      const double half = duration / 2;
      const int raised = t < half ? 1 : 0;
      const double local = t < half ? t : t - half;
      const double w = smoothstep(local / 0.5) * smoothstep((half - local) / 0.5);
      p.hip_flex[raised] = w * deg(50);
      p.knee[raised] = w * deg(85);
      p.hip_abd[1 - raised] = deg(3);
      p.side_lean = (raised == 1 ? 1 : -1) * w * deg(4);
      for (int i = 0; i < 2; ++i) p.shoulder_abd[i] = deg(28) + w * deg(40);
      break;
    }
    case Kind::Gestures: {
      // Four gestures of equal length: both arms up sideways, left reach, right reach, right wave.
      const double each = duration / 4;
      const int g = std::min(3, static_cast<int>(t / each));
      const double local = t - g * each;
      const double w =
          smoothstep(local / (0.35 * each)) * smoothstep((each - local) / (0.35 * each));
      if (g == 0) {
        for (int i = 0; i < 2; ++i) p.shoulder_abd[i] = deg(28) + w * deg(122);
      } else if (g == 1 || g == 2) {
        const int arm = g == 1 ? 0 : 1;
        p.shoulder_flex[arm] = w * deg(85);
        p.shoulder_abd[arm] = deg(28) - w * deg(18);
        p.elbow[arm] = deg(12) * (1 - w);
        p.lean = w * deg(8);
      } else {
        p.shoulder_abd[1] = deg(28) + w * deg(105);
        p.elbow[1] = deg(12) + w * (deg(50) + deg(25) * std::sin(2 * M_PI * 2.0 * local));
      }
      break;
    }
  }
  return p;
}

KinematicPose lerp(const KinematicPose& a, const KinematicPose& b, double w) {
  KinematicPose p = a;
  auto mix = [w](double x, double y) { return (1 - w) * x + w * y; };
  p.pelvis.z() = mix(a.pelvis.z(), b.pelvis.z());
  p.lean = mix(a.lean, b.lean);
  p.side_lean = mix(a.side_lean, b.side_lean);
  for (int i = 0; i < 2; ++i) {
    p.hip_flex[i] = mix(a.hip_flex[i], b.hip_flex[i]);
    p.hip_abd[i] = mix(a.hip_abd[i], b.hip_abd[i]);
    p.knee[i] = mix(a.knee[i], b.knee[i]);
    p.shoulder_flex[i] = mix(a.shoulder_flex[i], b.shoulder_flex[i]);
    p.shoulder_abd[i] = mix(a.shoulder_abd[i], b.shoulder_abd[i]);
    p.elbow[i] = mix(a.elbow[i], b.elbow[i]);
  }
  return p;
}

std::vector<Segment> plan(const std::string& name, double total) {
  const double lead = std::min(0.5, 0.1 * total);  // neutral standing first
  const double rest = total - lead;
  if (name == "walk") return {{Kind::Neutral, lead}, {Kind::Walk, rest}};
  if (name == "jog") return {{Kind::Neutral, lead}, {Kind::Jog, rest}};
  if (name == "balance") return {{Kind::Neutral, lead}, {Kind::Balance, rest}};
  if (name == "gestures") return {{Kind::Neutral, lead}, {Kind::Gestures, rest}};
  if (name == "combo")
    return {{Kind::Neutral, lead},
            {Kind::Walk, 0.4 * rest},
            {Kind::Jog, 0.3 * rest},
            {Kind::Balance, 0.3 * rest}};
  std::string valid;
  for (const std::string& n : builtinMotionNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw Error("unknown built-in motion '" + name + "' (valid: " + valid + ")");
}

}  // namespace

const std::vector<std::string>& builtinMotionNames() {
  static const std::vector<std::string> names = {"walk", "jog", "balance", "gestures", "combo"};
  return names;
}

Motion builtinMotion(const std::string& name, int frames, double fps, double height) {
  if (frames < 1) throw Error("a motion needs at least one frame");
  if (!(fps > 0)) throw Error("frame rate must be positive");
  const BodyDimensions body = BodyDimensions::fromHeight(height);
  const std::vector<Segment> segments = plan(name, frames / fps);
  const double blend = 0.35;  // seconds of cross-fade between segments
  const double radius =
      1.0;  // walking path: a circle of 1 m radius around the origin, from (0, -1)
  Motion m;
  m.fps = fps;
  double travelled = 0.0, phase = 0.0;
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    // Segment and cross-fade weight towards the next one.
    double start = 0.0;
    std::size_t s = 0;
    while (s + 1 < segments.size() && t >= start + segments[s].duration)
      start += segments[s++].duration;
    const double local = t - start;
    const Segment& seg = segments[s];
    double w = 0.0;
    if (s + 1 < segments.size()) w = smoothstep((local - (seg.duration - blend)) / blend);
    const Kind next = s + 1 < segments.size() ? segments[s + 1].kind : seg.kind;
    const double speed = (1 - w) * speedOf(seg.kind) + w * speedOf(next);
    const double hz = (1 - w) * gaitHz(seg.kind) + w * gaitHz(next);
    if (f > 0) {
      travelled += speed / fps;
      phase += 2 * M_PI * hz / fps;
    }
    KinematicPose p = anglesOf(seg.kind, phase, local, seg.duration, body);
    if (w > 0) p = lerp(p, anglesOf(next, phase, 0.0, segments[s + 1].duration, body), w);
    // Position on the circle (counter-clockwise), facing along it.
    const double a = travelled / radius;
    p.pelvis.x() = radius * std::cos(a - M_PI / 2);
    p.pelvis.y() = radius * std::sin(a - M_PI / 2);
    p.heading = a;
    m.frames.push_back(forwardKinematics(body, p));
  }
  return m;
}

}  // namespace voxcap

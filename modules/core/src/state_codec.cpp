#include "voxcap/core/state_codec.h"

#include <cstdio>
#include <cstdlib>

#include "voxcap/core/error.h"

namespace voxcap {

StateWriter& StateWriter::real(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%a ", v);
  out_ << buf;
  return *this;
}

StateWriter& StateWriter::integer(long long v) {
  out_ << v << ' ';
  return *this;
}

StateWriter& StateWriter::skeleton(const Skeleton& s) {
  for (int j = 0; j < kNumJoints; ++j) flag(s.valid[j]).vector3(s.position[j]);
  return *this;
}

StateWriter& StateWriter::model(const BodyModel& m) {
  for (const Cylinder& c : m.cylinders())
    integer(idx(c.part))
        .integer(idx(c.proximal))
        .integer(idx(c.distal))
        .real(c.radius)
        .real(c.length)
        .real(c.distal_extension)
        .real(c.proximal_inset);
  return *this;
}

std::string StateReader::token() {
  std::string t;
  if (!(in_ >> t)) throw Error("state: ends early (a checkpoint cut short?)");
  return t;
}

double StateReader::real() {
  const std::string t = token();
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size()) throw Error("state: '" + t + "' is not a number");
  return v;
}

long long StateReader::integer() {
  const std::string t = token();
  char* end = nullptr;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (end != t.c_str() + t.size()) throw Error("state: '" + t + "' is not an integer");
  return v;
}

Eigen::Vector3d StateReader::vector3() {
  const double x = real(), y = real();
  return {x, y, real()};
}

Skeleton StateReader::skeleton() {
  Skeleton s;
  for (int j = 0; j < kNumJoints; ++j) {
    const bool valid = flag();
    s.position[j] = vector3();
    s.valid[j] = valid;
  }
  return s;
}

BodyModel StateReader::model() {
  BodyModel m;
  for (int i = 0; i < kNumParts; ++i) {
    const long long part = integer(), proximal = integer(), distal = integer();
    if (part < 1 || part > kNumParts || proximal < 0 || proximal >= kNumJoints || distal < 0 ||
        distal >= kNumJoints)
      throw Error("state: body model part or joint out of range");
    Cylinder& c = m.cylinder(static_cast<BodyPart>(part));
    c.part = static_cast<BodyPart>(part);
    c.proximal = static_cast<Joint>(proximal);
    c.distal = static_cast<Joint>(distal);
    c.radius = real();
    c.length = real();
    c.distal_extension = real();
    c.proximal_inset = real();
  }
  return m;
}

}  // namespace voxcap

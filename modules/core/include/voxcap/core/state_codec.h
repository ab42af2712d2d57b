#pragma once
// A small exact text codec for the state a stage carries from frame to frame (for `voxcap run
// --resume`): whitespace-separated tokens, doubles in hexadecimal floating point (%a), so a state
// written and read back is bit-identical and a resumed run gives the same numbers.

#include <sstream>
#include <string>

#include "voxcap/core/body_model.h"
#include "voxcap/core/skeleton.h"

namespace voxcap {

class StateWriter {
 public:
  StateWriter& real(double v);
  StateWriter& integer(long long v);
  StateWriter& flag(bool v) { return integer(v ? 1 : 0); }
  StateWriter& vector3(const Eigen::Vector3d& v) { return real(v.x()).real(v.y()).real(v.z()); }
  StateWriter& skeleton(const Skeleton& s);
  StateWriter& model(const BodyModel& m);
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

// Throws voxcap::Error("state: ...") when the text ends early or a token is not what it should be.
class StateReader {
 public:
  explicit StateReader(const std::string& text) : in_(text) {}
  double real();
  long long integer();
  bool flag() { return integer() != 0; }
  Eigen::Vector3d vector3();
  Skeleton skeleton();
  BodyModel model();

 private:
  std::string token();
  std::istringstream in_;
};

}  // namespace voxcap

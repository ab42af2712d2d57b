#include "voxcap/io/number_text.h"

#include <cmath>
#include <cstdlib>

namespace voxcap {

bool parseNumber(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value);
}

}  // namespace voxcap

#pragma once
// One cell of a CSV file read as a number, as every CSV reader of voxcap takes it.

#include <string>

namespace voxcap {

// True when the whole of `text` is one finite number (std::strtod's syntax, nothing after it),
// which is then in `value`; false for an empty cell, trailing text, inf or nan.
bool parseNumber(const std::string& text, double& value);

}  // namespace voxcap

#pragma once
// Errors voxcap raises for bad input or configuration. Every message names what it is about
// (a file, a stage option, a frame) so a user can act on it without reading the code.

#include <stdexcept>
#include <string>

namespace voxcap {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<path>: <problem>" — the form every file-related error takes.
inline Error fileError(const std::string& path, const std::string& problem) {
  return Error(path + ": " + problem);
}

}  // namespace voxcap

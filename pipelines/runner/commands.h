#pragma once
// The `voxcap` sub-commands. Each returns the process exit code; errors are thrown as voxcap::Error
// and printed by main().

#include <string>
#include <vector>

namespace voxcap::cli {

struct RunArgs {
  std::string pipeline, dataset, out, frames;
  std::vector<std::string> overrides;
  bool quiet = false;
};
int runCommand(const RunArgs& args);

int stagesCommand();
int validateCommand(const std::string& pipeline, const std::vector<std::string>& overrides);

struct EvalArgs {
  std::string truth, estimate, out;
};
int evalCommand(const EvalArgs& args);

}  // namespace voxcap::cli

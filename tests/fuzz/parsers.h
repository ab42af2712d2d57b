#pragma once
// The inputs the fuzz targets (fuzz_*.cpp, built by scripts/fuzz.sh with clang's libFuzzer) and the
// corpus regression test (tests/fuzz_regression_test.cpp) feed to voxcap's readers. Each returns
// whether the input was accepted; a rejected input must end in voxcap::Error (a clear message), so
// any other exception, a crash or a sanitizer report is a bug.

#include <string>

namespace voxcap::fuzz {

bool rigYaml(const std::string& data);
bool bvh(const std::string& data);
bool jointsCsv(const std::string& data);
bool pipelineYaml(const std::string& data);
// A batch manifest, read both as YAML and as CSV: accepted when either reads it.
bool manifest(const std::string& data);

}  // namespace voxcap::fuzz

// libFuzzer target (scripts/fuzz.sh): arbitrary bytes as a batch manifest (YAML and CSV).
#include <cstddef>
#include <cstdint>
#include <string>

#include "parsers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  voxcap::fuzz::manifest(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}

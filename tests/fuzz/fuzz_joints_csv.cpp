// libFuzzer target (scripts/fuzz.sh): arbitrary bytes as a joints_csv input.
#include <cstddef>
#include <cstdint>
#include <string>

#include "parsers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  voxcap::fuzz::jointsCsv(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}

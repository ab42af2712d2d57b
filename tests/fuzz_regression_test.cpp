// Every input in tests/fuzz/corpus/<reader>/ (seeds, and any input that once crashed a fuzz target,
// kept as a regression) goes through its reader: accepted, or refused with voxcap::Error, never
// anything else. scripts/fuzz.sh runs the libFuzzer targets on the same readers.

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "fuzz/parsers.h"
#include "scene.h"

namespace fs = std::filesystem;

namespace {

int runCorpus(const std::string& reader, bool (*parse)(const std::string&), int* accepted) {
  const fs::path dir = fs::path(voxcap::test::sourceDir()) / "tests" / "fuzz" / "corpus" / reader;
  int n = 0;
  *accepted = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    const std::string data((std::istreambuf_iterator<char>(in)), {});
    INFO(e.path().string());
    bool ok = false;
    CHECK_NOTHROW(ok = parse(data));
    *accepted += ok;
    ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("every fuzz corpus input is accepted or refused with a clear error", "[fuzz]") {
  const std::pair<const char*, bool (*)(const std::string&)> readers[] = {
      {"rig", voxcap::fuzz::rigYaml}, {"bvh", voxcap::fuzz::bvh}, {"joints_csv", voxcap::fuzz::jointsCsv},
      {"pipeline", voxcap::fuzz::pipelineYaml}};
  for (const auto& [name, parse] : readers) {
    INFO(name);
    int accepted = 0;
    const int n = runCorpus(name, parse, &accepted);
    CHECK(n >= 2);         // at least a good seed and a bad one
    CHECK(accepted >= 1);  // the good seed still reads
    CHECK(accepted < n);   // and a bad one is still refused
  }
}

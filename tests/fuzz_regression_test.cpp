// Every input in tests/fuzz/corpus/<reader>/ (seeds, and any input that once crashed a fuzz target,
// kept as a regression) goes through its reader: accepted, or refused with voxcap::Error, never
// anything else. scripts/fuzz.sh runs the libFuzzer targets on the same readers. BVH seeds are not
// kept as files (motion data comes from ../shared/data only): they are made here from voxcap's own
// export of a built-in motion, whole and damaged.

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "fuzz/parsers.h"
#include "scene.h"
#include "voxcap/exports/bvh_export.h"
#include "voxcap/motion/procedural_motion.h"

namespace fs = std::filesystem;

namespace {

// BVH seeds: a short export of a built-in motion, the same cut in half, and with a wrong frame
// count.
std::vector<std::string> bvhSeeds() {
  voxcap::PoseTrack track;
  const voxcap::Motion m = voxcap::builtinMotion("walk", 3, 60);
  for (int f = 0; f < m.frameCount(); ++f)
    track.frames.push_back({f, m.frames[f], 0.0, false, std::nullopt});
  const std::string good = voxcap::bvhText(track);
  std::string wrong_count = good;
  wrong_count.replace(wrong_count.find("Frames: 3"), 9, "Frames: 4");
  return {good, good.substr(0, good.size() / 2), wrong_count};
}

int runCorpus(const std::string& reader, bool (*parse)(const std::string&), int* accepted) {
  const fs::path dir = fs::path(voxcap::test::sourceDir()) / "tests" / "fuzz" / "corpus" / reader;
  std::vector<std::pair<std::string, std::string>> inputs;  // name, data
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    inputs.emplace_back(e.path().string(), std::string((std::istreambuf_iterator<char>(in)), {}));
  }
  if (reader == "bvh")
    for (const std::string& seed : bvhSeeds()) inputs.emplace_back("generated BVH seed", seed);
  *accepted = 0;
  for (const auto& [name, data] : inputs) {
    INFO(name);
    bool ok = false;
    CHECK_NOTHROW(ok = parse(data));
    *accepted += ok;
  }
  return static_cast<int>(inputs.size());
}

}  // namespace

TEST_CASE("every fuzz corpus input is accepted or refused with a clear error", "[fuzz]") {
  const std::pair<const char*, bool (*)(const std::string&)> readers[] = {
      {"rig", voxcap::fuzz::rigYaml},
      {"bvh", voxcap::fuzz::bvh},
      {"joints_csv", voxcap::fuzz::jointsCsv},
      {"pipeline", voxcap::fuzz::pipelineYaml},
      {"manifest", voxcap::fuzz::manifest}};
  for (const auto& [name, parse] : readers) {
    INFO(name);
    int accepted = 0;
    const int n = runCorpus(name, parse, &accepted);
    CHECK(n >= 2);         // at least a good seed and a bad one
    CHECK(accepted >= 1);  // the good seed still reads
    CHECK(accepted < n);   // and a bad one is still refused
  }
}

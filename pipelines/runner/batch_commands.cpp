#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "voxcap/batch/batch_runner.h"
#include "voxcap/core/error.h"

namespace fs = std::filesystem;

namespace voxcap::cli {

int batchCommand(const BatchArgs& args) {
  const Manifest manifest = readManifest(args.manifest);
  if (args.list) {
    for (std::size_t i = 0; i < manifest.takes.size(); ++i)
      std::printf("%zu\t%s\t%s\n", i, manifest.takes[i].name.c_str(),
                  manifest.takes[i].dataset.c_str());
    return 0;
  }
  if (args.out.empty()) throw Error("batch: --out DIR is required");
  BatchSummary summary;
  if (args.summary_only) {
    summary = writeBatchSummary(manifest, args.out);
  } else {
    BatchOptions o;
    o.out_dir = args.out;
    o.jobs = args.jobs;
    o.resume = args.resume;
    o.only = args.takes;
    o.progress = !args.quiet;
    o.write_summary = args.takes.empty();
    std::error_code ec;
    o.voxcap = fs::read_symlink("/proc/self/exe", ec).string();
    if (ec)
      throw Error("batch: cannot find the voxcap binary to run the takes with: " + ec.message());
    summary = runBatch(manifest, o);
    if (!args.takes.empty()) {
      // One task of an array: its own takes decide the exit code.
      int bad = 0;
      for (int i : args.takes) bad += summary.records[i].state != "ok";
      return bad ? 3 : 0;
    }
  }
  std::printf("%zu takes: %d ok, %d failed, %d not finished\n", manifest.takes.size(), summary.ok,
              summary.failed, summary.unfinished);
  for (std::size_t i = 0; i < manifest.takes.size(); ++i)
    if (summary.records[i].state != "ok")
      std::printf("  %s: %s%s%s\n", manifest.takes[i].name.c_str(),
                  summary.records[i].state.c_str(), summary.records[i].error.empty() ? "" : ": ",
                  summary.records[i].error.c_str());
  std::printf("summary: %s\n", (fs::path(args.out) / "batch.csv").string().c_str());
  std::printf("report:  %s\n", (fs::path(args.out) / "batch.html").string().c_str());
  return summary.ok == static_cast<int>(manifest.takes.size()) ? 0 : 3;
}

}  // namespace voxcap::cli

// Track a dataset with a pipeline through voxcap's library, and print each frame's joints.
// Build against an installed voxcap: see examples/CMakeLists.txt and docs/library.md.
// Usage: track_dataset PIPELINE.yaml DATASET_DIR OUT_DIR

#include <cstdio>

#include "builtin_stages.h"
#include "voxcap/core/error.h"
#include "voxcap/io/dataset.h"
#include "voxcap/pipeline/runner.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s PIPELINE.yaml DATASET_DIR OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    voxcap::Pipeline pipeline = voxcap::Pipeline::load(argv[1], voxcap::builtinStages());
    voxcap::RunOptions options;
    options.out_dir = argv[3];
    options.progress = false;
    const voxcap::RunSummary run =
        voxcap::runPipeline(pipeline, voxcap::Dataset::open(argv[2]), options);
    for (const voxcap::PoseRecord& record : run.poses.frames) {
      std::printf("frame %d", record.frame);
      for (int j = 0; j < voxcap::kNumJoints; ++j) {
        const auto joint = static_cast<voxcap::Joint>(j);
        if (record.pose.has(joint))
          std::printf(" %s %.3f %.3f %.3f", voxcap::jointName(joint), record.pose[joint].x(),
                      record.pose[joint].y(), record.pose[joint].z());
      }
      std::printf("\n");
    }
  } catch (const voxcap::Error& e) {
    std::fprintf(stderr, "track_dataset: %s\n", e.what());
    return 1;
  }
  return 0;
}

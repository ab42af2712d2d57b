#pragma once
// A batch manifest: the takes `voxcap batch` runs, one `voxcap run` each. YAML or CSV.
//
// YAML: a map with optional defaults and a list of takes (or the list alone):
//   pipeline: pipelines/track.yaml          # default for every take
//   overrides: [--carve.sfs.voxel_size=0.02]
//   takes:
//     - dataset: s01/walk                   # required
//       name: s01_walk                      # default: the dataset folder's name
//       pipeline: pipelines/paper.yaml
//       overrides: [--track.hierarchical.icp_iterations=5]
//       frames: "0:300"
// CSV: a header naming the columns, `dataset` required, then name, pipeline, frames and
// overrides (space-separated in one cell) in any order.
// Relative paths are relative to the manifest's folder.

#include <string>
#include <vector>

namespace voxcap {

struct Take {
  std::string name;     // unique in the manifest; the take's folder under <out>/takes/
  std::string dataset;  // absolute, or as given when the manifest's folder is unknown
  std::string pipeline;
  std::vector<std::string> overrides;  // --<stage>.<option>=<value>
  std::string frames;                  // A:B, empty for all
  int line = 0;                        // where the manifest gives it (1-based)
};

struct Manifest {
  std::string path;
  std::vector<Take> takes;
};

// `text` as a manifest named `name` (for messages), with relative paths resolved against
// `base_dir`. Throws voxcap::Error naming the file, line and problem (an unknown key is named
// with the valid ones).
Manifest parseManifest(const std::string& text, const std::string& name,
                       const std::string& base_dir);
// The file at `path`: CSV when it ends in .csv, else YAML.
Manifest readManifest(const std::string& path);

}  // namespace voxcap

#pragma once
// One entry point for every calibration format voxcap converts, by name: `voxcap rig import
// --from NAME` and `voxcap rig export --to NAME`. Each format's reader and writer has its own
// header; this file only dispatches.

#include <string>
#include <vector>

#include "voxcap/core/camera.h"

namespace voxcap {

// The names accepted, in the order help text lists them.
const std::vector<std::string>& rigFormatNames();

// The cameras of `path` in format `format`: a Calib.toml (pose2sim), a folder with intri.yml and
// extri.yml (easymocap), a folder of <camera>.yml (opencv), a folder of <camera>.cal (humaneva).
// Throws voxcap::Error naming the valid formats for an unknown one, and the file and key for a bad
// file. Sequence facts the format lacks (fps, frame_count, volume) are left at the Rig's defaults.
Rig importRig(const std::string& format, const std::string& path);

// Writes `rig`'s cameras in `format` to `path` (a file for pose2sim, else a folder).
void exportRig(const std::string& format, const Rig& rig, const std::string& path);

}  // namespace voxcap

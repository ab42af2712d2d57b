// `voxcap import video` and `voxcap import humaneva`: recordings into datasets of the spec.

#include <cstdio>
#include <map>

#include "commands.h"
#include "voxcap/core/error.h"
#include "voxcap/importers/humaneva.h"
#include "voxcap/importers/recording_import.h"
#include "voxcap/io/rig_io.h"
#include "voxcap/pipeline/runner.h"

namespace voxcap::cli {
namespace {

void applyCommon(const ImportArgs& args, RecordingImport& rec) {
  rec.out = args.out;
  rec.image_format = args.image_format;
  if (!args.frames.empty()) parseFrameRange(args.frames, rec.first_frame, rec.end_frame);
  rec.silhouettes = args.silhouettes != "none";
  if (rec.silhouettes) rec.extract.method = parseExtractMethod(args.silhouettes);
  if (!(args.threshold > 0)) throw Error("--threshold must be positive");
  rec.extract.foreground.threshold = args.threshold;
}

void printSummary(const std::string& out, const ImportSummary& s) {
  std::printf("wrote %s: %d frames x %d cameras (%d camera frames missing) in %.1f s\n",
              out.c_str(), s.frames, s.cameras, s.camera_frames_missing, s.seconds);
}

}  // namespace

int importVideoCommand(const ImportArgs& args) {
  RecordingImport rec;
  rec.rig = readRig(args.rig);
  std::map<std::string, int> offsets;
  std::map<std::string, std::string> backgrounds;
  for (const std::string& o : args.offsets) {
    const auto [cam, value] = splitAssignment(o, "--offset");
    try {
      offsets[cam] = std::stoi(value);
    } catch (const std::exception&) {
      throw Error("--offset '" + o + "': the offset must be a whole number of frames");
    }
  }
  for (const std::string& b : args.backgrounds)
    backgrounds.insert(splitAssignment(b, "--background"));
  for (const std::string& v : args.videos) {
    const auto [cam, path] = splitAssignment(v, "--video");
    rec.recordings.push_back({cam, path, offsets.count(cam) ? offsets[cam] : 0,
                              backgrounds.count(cam) ? backgrounds[cam] : ""});
  }
  for (const auto& [cam, off] : offsets) {
    bool found = false;
    for (const CameraRecording& r : rec.recordings) found = found || r.camera == cam;
    if (!found) throw Error("--offset names camera '" + cam + "', which has no --video");
  }
  applyCommon(args, rec);
  printSummary(args.out, importRecording(rec, terminalProgress("import", args.quiet)));
  return 0;
}

int importHumanEvaCommand(const ImportArgs& args) {
  HumanEvaImport imp;
  imp.subject_dir = args.subject_dir;
  imp.sequence = args.sequence;
  imp.cameras = args.cameras;
  imp.background_sequence = args.background_sequence;
  imp.first_image_index = args.first_image_index;
  applyCommon(args, imp.recording);
  const HumanEvaSummary s = importHumanEva(imp, terminalProgress("import", args.quiet));
  printSummary(args.out, s.import);
  std::string offsets;
  for (std::size_t c = 0; c < s.cameras.size(); ++c)
    offsets += (c ? ", " : "") + s.cameras[c] + " " + std::to_string(s.sync.offsets[c]);
  std::printf(
      "frame offsets: %s (largest sync rounding %.2f frames); mocap frame of dataset frame 0: "
      "%.2f\n",
      offsets.c_str(), s.sync.max_residual, s.sync.mocap_first);
  return 0;
}

}  // namespace voxcap::cli

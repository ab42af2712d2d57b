// `voxcap calibrate`, `voxcap calibrate check` and `voxcap calibrate synth` (calib/).

#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "voxcap/calib/rig_check.h"
#include "voxcap/calib/session.h"
#include "voxcap/calib/synthetic_session.h"
#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/io/rig_io.h"
#include "voxcap/synth/rig_presets.h"

namespace fs = std::filesystem;

namespace voxcap::cli {
namespace {

BoardSpec boardOf(const CalibrateArgs& args) {
  if (!(args.square > 0))
    throw Error("--square must be the side of one square in metres, e.g. 0.1");
  if (args.board == "charuco") {
    // For ChArUco boards --pattern counts squares, as OpenCV's CharucoBoard::create does.
    return BoardSpec::charuco(BoardSpec::parsePattern(args.pattern), args.square,
                              args.marker > 0 ? args.marker : 0.75 * args.square, args.dictionary);
  }
  if (args.board != "chessboard")
    throw Error("--board '" + args.board + "' (valid: chessboard, charuco)");
  BoardSpec spec;
  spec.inner_corners = BoardSpec::parsePattern(args.pattern);
  spec.square_m = args.square;
  return spec;
}

}  // namespace

int calibrateCommand(const CalibrateArgs& args) {
  if (args.images.empty() || args.out.empty())
    throw Error("voxcap calibrate needs --images DIR and --out rig.yaml (see --help)");
  const BoardSpec spec = boardOf(args);
  std::vector<Camera> known;
  if (!args.intrinsics.empty()) known = readRig(args.intrinsics).cameras;
  IntrinsicsOptions options;
  options.fix_k3 = !args.free_k3;
  const std::string overlays = (fs::path(args.out).parent_path() / "calibration").string();
  const SessionResult r = calibrateSession(args.images, spec, options, known, overlays);
  std::printf("%s", r.report().c_str());
  Rig rig = r.rig.rig;
  rig.fps = args.fps;
  writeRig(args.out, rig);
  std::printf(
      "wrote %s (%zu cameras); the floor images with the world axes drawn: "
      "%s/floor_axes_<camera>.png\n",
      args.out.c_str(), rig.cameras.size(), overlays.c_str());
  return 0;
}

int calibrateCheckCommand(const CalibrateArgs& args) {
  if (args.rig.empty() || args.images.empty())
    throw Error("voxcap calibrate check needs --rig rig.yaml and --images DIR");
  const RigCheck check = checkRig(readRig(args.rig), args.images, boardOf(args), args.tolerance);
  std::printf("%s", check.report().c_str());
  for (const auto& [cam, rms] : check.camera_rms_px)
    if (rms > args.tolerance) return 3;  // a camera is off: scripts can tell
  return 0;
}

int calibrateBoardCommand(const CalibrateArgs& args) {
  if (args.out.empty()) throw Error("voxcap calibrate board needs --out board.png");
  const BoardSpec spec = boardOf(args);
  const int pps = 200;
  writeImageFile(args.out, boardImage(spec, pps));
  std::printf("wrote %s: %s, %d px per square; print it so that one square is %.1f mm\n",
              args.out.c_str(), spec.text().c_str(), pps, spec.square_m * 1000);
  return 0;
}

int calibrateSynthCommand(const CalibrateArgs& args) {
  if (args.out.empty()) throw Error("voxcap calibrate synth needs --out DIR");
  const Rig rig = rigPreset(args.rig.empty() ? "he4" : args.rig);
  writeSyntheticSession(rig, boardOf(args), args.out, args.views, args.seed);
  writeRig((fs::path(args.out) / "true_rig.yaml").string(), rig);
  std::printf(
      "wrote a calibration session of %zu cameras to %s (intrinsics/, floor/, views/) and the rig "
      "it was rendered "
      "from, true_rig.yaml\n",
      rig.cameras.size(), args.out.c_str());
  return 0;
}

}  // namespace voxcap::cli

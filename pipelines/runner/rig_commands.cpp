// `voxcap rig import` and `voxcap rig export`: rig.yaml to and from other tools' calibration files.

#include <cstdio>
#include <sstream>

#include "commands.h"
#include "voxcap/core/error.h"
#include "voxcap/io/rig_io.h"
#include "voxcap/rig_formats/rig_formats.h"

namespace voxcap::cli {
namespace {

Box3d parseVolume(const std::string& text) {
  std::istringstream in(text);
  Box3d box;
  for (int i = 0; i < 6; ++i) {
    double v = 0;
    if (!(in >> v))
      throw Error("--volume '" + text +
                  "': expected six numbers, min x y z then max x y z (metres)");
    (i < 3 ? box.min : box.max)(i % 3) = v;
  }
  std::string rest;
  if (in >> rest) throw Error("--volume '" + text + "': more than six numbers");
  if (!box.valid()) throw Error("--volume '" + text + "': max must exceed min on every axis");
  return box;
}

}  // namespace

int rigImportCommand(const RigArgs& args) {
  Rig rig = importRig(args.format, args.in);
  if (!(args.fps > 0))
    throw Error(args.in + ": a " + args.format + " calibration has no frame rate; give --fps");
  rig.fps = args.fps;
  if (!args.volume.empty()) rig.volume = parseVolume(args.volume);
  if (!args.image_size.empty()) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(args.image_size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x' ||
        w < 1 || h < 1)
      throw Error("--image-size '" + args.image_size + "': expected WxH, e.g. 1920x1080");
    for (Camera& cam : rig.cameras) {
      cam.width = w;
      cam.height = h;
    }
  }
  writeRig(args.out, rig);
  // Read back through the dataset reader, so what was written is what a run will accept (the
  // volume in front of every camera, among others).
  readRig(args.out);
  std::printf("wrote %s: %zu cameras from %s\n", args.out.c_str(), rig.cameras.size(),
              args.in.c_str());
  return 0;
}

int rigExportCommand(const RigArgs& args) {
  const Rig rig = readRig(args.in);
  exportRig(args.format, rig, args.out);
  std::printf("wrote %s: %zu cameras as %s\n", args.out.c_str(), rig.cameras.size(),
              args.format.c_str());
  return 0;
}

}  // namespace voxcap::cli

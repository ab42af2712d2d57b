#include "voxcap/rig_formats/humaneva_calib.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "format_support.h"
#include "voxcap/importers/humaneva.h"
#include "voxcap/io/atomic_file.h"

namespace fs = std::filesystem;

namespace voxcap {

Rig readHumanEvaCalib(const std::string& folder) {
  if (!fs::is_directory(folder))
    throw fileError(folder, "not a folder (the humaneva format is one <camera>.cal per camera)");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().extension() == ".cal") files.push_back(entry.path());
  if (files.empty()) throw fileError(folder, "no <camera>.cal files");
  std::sort(files.begin(), files.end());
  Rig rig;
  for (const fs::path& f : files) {
    Camera cam = cameraFromBouguet(readBouguetCal(f.string()), f.stem().string(), 1, 1);
    formatSupport::sizeFromPrincipalPoint(cam);
    formatSupport::checkCamera(cam, f.string());
    rig.cameras.push_back(cam);
  }
  spdlog::warn(
      "{}: .cal files give no image size; each camera's is taken with its principal point at the "
      "centre (the first is {}x{}; HumanEva-II's cameras are 656x490): check it, or give "
      "--image-size",
      folder, rig.cameras.front().width, rig.cameras.front().height);
  return rig;
}

void writeHumanEvaCalib(const std::string& folder, const Rig& rig) {
  createOutputFolder(folder);
  for (const Camera& cam : rig.cameras) {
    const BouguetCalibration cal = bouguetFromCamera(cam);
    std::string text;
    auto line = [&](std::initializer_list<double> values) {
      for (double v : values) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g ", v);
        text += buf;
      }
      text.back() = '\n';
    };
    line({cal.fc.x(), cal.fc.y()});
    line({cal.cc.x(), cal.cc.y()});
    line({cal.alpha_c});
    line({cal.kc[0], cal.kc[1], cal.kc[2], cal.kc[3], cal.kc[4]});
    for (int r = 0; r < 3; ++r) line({cal.R(r, 0), cal.R(r, 1), cal.R(r, 2)});
    line({cal.T_mm.x(), cal.T_mm.y(), cal.T_mm.z()});
    writeTextFile((fs::path(folder) / (cam.name + ".cal")).string(), text);
  }
}

}  // namespace voxcap

#include "voxcap/rig_formats/rig_formats.h"

#include "voxcap/core/error.h"
#include "voxcap/rig_formats/easymocap_calib.h"
#include "voxcap/rig_formats/humaneva_calib.h"
#include "voxcap/rig_formats/opencv_calib.h"
#include "voxcap/rig_formats/pose2sim_calib.h"

namespace voxcap {
namespace {

std::string validNames() {
  std::string s;
  for (const std::string& n : rigFormatNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void checkKnown(const std::string& format) {
  for (const std::string& n : rigFormatNames())
    if (n == format) return;
  throw Error("unknown calibration format '" + format + "' (valid: " + validNames() + ")");
}

}  // namespace

const std::vector<std::string>& rigFormatNames() {
  static const std::vector<std::string> names = {"pose2sim", "easymocap", "opencv", "humaneva"};
  return names;
}

Rig importRig(const std::string& format, const std::string& path) {
  checkKnown(format);
  if (format == "easymocap") return readEasyMocapCalib(path);
  if (format == "opencv") return readOpenCvCalib(path);
  if (format == "humaneva") return readHumanEvaCalib(path);
  return readPose2SimCalib(path);
}

void exportRig(const std::string& format, const Rig& rig, const std::string& path) {
  checkKnown(format);
  if (format == "easymocap") return writeEasyMocapCalib(path, rig);
  if (format == "opencv") return writeOpenCvCalib(path, rig);
  if (format == "humaneva") return writeHumanEvaCalib(path, rig);
  writePose2SimCalib(path, rig);
}

}  // namespace voxcap

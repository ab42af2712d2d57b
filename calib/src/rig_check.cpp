#include "voxcap/calib/rig_check.h"

#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "detail.h"
#include "pose_refinement.h"
#include "voxcap/calib/rig_calibration.h"
#include "voxcap/calib/session.h"
#include "voxcap/core/error.h"

namespace voxcap {

using calib_detail::compose;

RigCheck checkRig(const Rig& rig, const std::string& dir, const BoardSpec& spec,
                  double tolerance_px) {
  const CalibrationFolder folder = scanCalibrationFolder(dir);
  const std::vector<RigView> views = detectRigViews(folder, spec);
  RigCheck check;
  const std::vector<cv::Point3f> object = spec.objectPoints();
  std::map<std::string, std::pair<double, int>> sums;
  for (const RigView& v : views) {
    std::vector<std::pair<const Camera*, const std::vector<cv::Point2f>*>> obs;
    for (const auto& [name, corners] : v.corners) {
      const int c = rig.cameraIndex(name);
      if (c < 0) {
        check.warnings.push_back("view " + v.name + ": camera " + name + " is not in the rig");
        continue;
      }
      obs.push_back({&rig.cameras[c], &corners});
    }
    if (obs.empty()) continue;
    if (obs.size() == 1)
      check.warnings.push_back("view " + v.name + " is seen by camera " + obs[0].first->name +
                               " only: not used");
    // Each camera against the board where the other cameras put it: a camera that moved cannot
    // pull the board towards itself.
    for (std::size_t k = 0; k < obs.size() && obs.size() > 1; ++k) {
      std::vector<std::pair<const Camera*, const std::vector<cv::Point2f>*>> others;
      for (std::size_t i = 0; i < obs.size(); ++i)
        if (i != k) others.push_back(obs[i]);
      std::vector<Rigid3d> pose{
          compose(others[0].first->cam_from_world.inverse(),
                  boardPoseInCamera(*others[0].first, *others[0].second, spec))};
      calib_detail::refinePoses(pose, {false},
                                [&](const std::vector<Rigid3d>& p, std::vector<double>& r) {
                                  r.clear();
                                  for (const auto& [cam, corners] : others)
                                    calib_detail::appendResiduals(*cam, p[0], *corners, object, r);
                                });
      const double e = reprojectionRms(*obs[k].first, pose[0], *obs[k].second, spec);
      check.entries.push_back({v.name, obs[k].first->name, e});
      sums[obs[k].first->name].first += e * e;
      sums[obs[k].first->name].second += 1;
    }
  }
  if (check.entries.empty()) {
    std::string hint;
    if (!folder.floor.empty()) {
      const std::vector<std::string> other = patternsFoundInstead(
          cv::imread(folder.floor.begin()->second, cv::IMREAD_GRAYSCALE), spec);
      if (!other.empty())
        hint = "; a board of " + other[0] + " inner corners is found in " +
               folder.floor.begin()->second + ": is --pattern right?";
    }
    throw fileError(dir, "the board (" + spec.text() +
                             ") is found in no floor or view image seen by two cameras" + hint);
  }
  for (const auto& [name, s] : sums) {
    check.camera_rms_px[name] = std::sqrt(s.first / s.second);
    if (check.camera_rms_px[name] > tolerance_px)
      check.warnings.push_back("camera " + name + " reprojects the board " +
                               std::to_string(check.camera_rms_px[name]) + " px off (tolerance " +
                               std::to_string(tolerance_px) +
                               " px): has it moved or been refocused since calibration?");
  }
  for (const Camera& cam : rig.cameras)
    if (!sums.count(cam.name))
      check.warnings.push_back("camera " + cam.name + " sees the board in no view: not checked");
  return check;
}

std::string RigCheck::report() const {
  std::ostringstream out;
  char buf[160];
  for (const Entry& e : entries) {
    std::snprintf(buf, sizeof(buf), "  view %-12s camera %-8s %.3f px\n", e.view.c_str(),
                  e.camera.c_str(), e.rms_px);
    out << buf;
  }
  for (const auto& [name, rms] : camera_rms_px) {
    std::snprintf(buf, sizeof(buf), "camera %s: RMS reprojection error %.3f px\n", name.c_str(),
                  rms);
    out << buf;
  }
  for (const std::string& w : warnings) out << "warning: " << w << "\n";
  return out.str();
}

}  // namespace voxcap

#include "voxcap/calib/rig_calibration.h"

#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <set>
#include <sstream>

#include "detail.h"
#include "pose_refinement.h"
#include "voxcap/calib/intrinsics.h"
#include "voxcap/core/error.h"

namespace voxcap {

using calib_detail::appendResiduals;
using calib_detail::compose;
using calib_detail::meanPose;
using calib_detail::refinePoses;

Rigid3d boardPoseInCamera(const Camera& cam, const std::vector<cv::Point2f>& corners,
                          const BoardSpec& spec) {
  cv::Mat rvec, tvec;
  const cv::Mat dist(1, 5, CV_64F, const_cast<double*>(cam.dist.data()));
  const std::vector<cv::Point3f> all = spec.objectPoints();
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  for (std::size_t i = 0; i < corners.size(); ++i)
    if (cornerSeen(corners[i])) object.push_back(all[i]), image.push_back(corners[i]);
  if (!cv::solvePnP(object, image, cv::Mat(opencvK(cam)), dist, rvec, tvec, false,
                    cv::SOLVEPNP_ITERATIVE))
    throw Error("camera " + cam.name + ": the board's pose cannot be found from its corners");
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Rigid3d out;
  cv::cv2eigen(R, out.rotation);
  cv::cv2eigen(tvec, out.translation);
  return out;
}

double reprojectionRms(const Camera& cam, const Rigid3d& world_from_board,
                       const std::vector<cv::Point2f>& corners, const BoardSpec& spec) {
  std::vector<double> r;
  appendResiduals(cam, world_from_board, corners, spec.objectPoints(), r);
  double s = 0;
  for (double x : r) s += x * x;
  return r.empty() ? 0.0 : std::sqrt(s / (r.size() / 2));
}

RigCalibrationResult calibrateRig(const std::vector<Camera>& cameras, const RigView& floor,
                                  const std::vector<RigView>& views, const BoardSpec& spec,
                                  bool refine) {
  RigCalibrationResult result;
  const int nc = static_cast<int>(cameras.size());
  auto index = [&](const std::string& name) {
    for (int c = 0; c < nc; ++c)
      if (cameras[c].name == name) return c;
    throw Error("board view '" + name + "' names a camera without intrinsics");
  };
  std::vector<RigView> all;
  all.push_back(floor);
  all.insert(all.end(), views.begin(), views.end());
  // cam_from_board of every (view, camera) with corners.
  std::vector<std::map<int, Rigid3d>> seen(all.size());
  for (std::size_t v = 0; v < all.size(); ++v)
    for (const auto& [name, corners] : all[v].corners)
      if (!corners.empty())
        seen[v][index(name)] = boardPoseInCamera(cameras[index(name)], corners, spec);
  if (seen[0].empty())
    throw Error("no camera sees the floor board (view '" + floor.name +
                "'): it defines the world frame");
  if (spec.symmetric())
    result.warnings.push_back("the board is symmetric (" + spec.text() +
                              "): cameras may be placed 180 degrees off");

  // The world: the floor board with Z up, i.e. turned over if its z axis points into the floor
  // (towards the side away from the cameras).
  double side = 0;
  for (const auto& [c, cam_from_board] : seen[0]) side += cam_from_board.inverse().translation.z();
  Rigid3d world_from_floor;
  if (side < 0) world_from_floor.rotation = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Rigid3d floor_from_world = world_from_floor.inverse();

  std::vector<Rigid3d> cam_from_world(nc);
  std::vector<bool> placed(nc, false);
  for (const auto& [c, cam_from_board] : seen[0]) {
    cam_from_world[c] = compose(cam_from_board, floor_from_world);
    placed[c] = true;
    result.placement.push_back(cameras[c].name + ": from the floor board");
  }
  // Chain the others in, the best-connected first.
  for (;;) {
    int best = -1;
    std::vector<Rigid3d> best_estimates;
    for (int j = 0; j < nc; ++j) {
      if (placed[j]) continue;
      std::vector<Rigid3d> estimates;
      for (std::size_t v = 1; v < all.size(); ++v) {
        if (!seen[v].count(j)) continue;
        for (const auto& [i, cam_i_from_board] : seen[v])
          if (placed[i])
            estimates.push_back(
                compose(compose(seen[v][j], cam_i_from_board.inverse()), cam_from_world[i]));
      }
      if (estimates.size() > best_estimates.size()) best = j, best_estimates = estimates;
    }
    if (best < 0) break;
    cam_from_world[best] = meanPose(best_estimates);
    placed[best] = true;
    result.placement.push_back(cameras[best].name + ": chained through " +
                               std::to_string(best_estimates.size()) + " shared view(s)");
  }
  std::string unplaced;
  for (int c = 0; c < nc; ++c)
    if (!placed[c]) unplaced += (unplaced.empty() ? "" : ", ") + cameras[c].name;
  if (!unplaced.empty())
    throw Error("camera(s) " + unplaced +
                " see neither the floor board nor a board view shared with a placed camera; "
                "record a view of the board seen at once by each of them and by a camera that sees "
                "the floor board");

  // Board poses in the world (the floor's fixed), from the first placed camera of each view.
  std::vector<Rigid3d> board(all.size());
  board[0] = world_from_floor;
  for (std::size_t v = 1; v < all.size(); ++v) {
    std::vector<Rigid3d> est;
    for (const auto& [c, cam_from_board] : seen[v])
      est.push_back(compose(cam_from_world[c].inverse(), cam_from_board));
    if (!est.empty()) board[v] = meanPose(est);
  }
  const std::vector<cv::Point3f> object = spec.objectPoints();
  // Parameters: the cameras' cam_from_world, then the boards' world_from_board.
  std::vector<Rigid3d> poses = cam_from_world;
  poses.insert(poses.end(), board.begin(), board.end());
  std::vector<bool> fixed(poses.size(), false);
  fixed[nc] = true;  // the floor board is the world
  for (std::size_t v = 1; v < all.size(); ++v) fixed[nc + v] = seen[v].empty();
  // Every (camera, view) observation, found once; the residuals are evaluated many times.
  struct Observation {
    int camera;
    std::size_t view;
    const std::vector<cv::Point2f>* corners;
  };
  std::vector<Observation> observations;
  for (std::size_t v = 0; v < all.size(); ++v)
    for (const auto& [name, corners] : all[v].corners)
      if (!corners.empty()) observations.push_back({index(name), v, &corners});
  std::vector<Camera> posed = cameras;
  auto residuals = [&](const std::vector<Rigid3d>& p, std::vector<double>& r) {
    r.clear();
    for (const Observation& o : observations) {
      posed[o.camera].cam_from_world = p[o.camera];
      appendResiduals(posed[o.camera], p[nc + o.view], *o.corners, object, r);
    }
  };
  if (refine) refinePoses(poses, fixed, residuals);

  result.rig.cameras = cameras;
  for (int c = 0; c < nc; ++c) result.rig.cameras[c].cam_from_world = poses[c];
  for (std::size_t v = 0; v < all.size(); ++v)
    if (!seen[v].empty()) result.board_poses[all[v].name] = poses[nc + v];
  for (int c = 0; c < nc; ++c) {
    double sum = 0;
    int n = 0;
    for (std::size_t v = 0; v < all.size(); ++v) {
      const auto it = all[v].corners.find(cameras[c].name);
      if (it == all[v].corners.end() || it->second.empty()) continue;
      const double e = reprojectionRms(result.rig.cameras[c], poses[nc + v], it->second, spec);
      sum += e * e * it->second.size();
      n += static_cast<int>(it->second.size());
    }
    result.rms_px[cameras[c].name] = n ? std::sqrt(sum / n) : 0.0;
    const Eigen::Vector3d centre = result.rig.cameras[c].centre();
    if (centre.z() < 0)
      result.warnings.push_back("camera " + cameras[c].name + " ends up below the floor (z = " +
                                std::to_string(centre.z()) + " m)");
    const double distance = centre.norm();
    if (distance > 30 || distance < 0.3)
      result.warnings.push_back("camera " + cameras[c].name + " is " + std::to_string(distance) +
                                " m from the floor board's origin: is --square the side of one "
                                "square in metres (0.1 for 10 cm)?");
  }
  return result;
}

std::string RigCalibrationResult::report() const {
  std::ostringstream out;
  char buf[256];
  for (const std::string& p : placement) out << "  " << p << "\n";
  for (const Camera& cam : rig.cameras) {
    const Eigen::Vector3d c = cam.centre();
    std::snprintf(
        buf, sizeof(buf), "  camera %s at (%.3f, %.3f, %.3f) m, RMS reprojection error %.3f px\n",
        cam.name.c_str(), c.x(), c.y(), c.z(), rms_px.count(cam.name) ? rms_px.at(cam.name) : 0.0);
    out << buf;
  }
  for (const std::string& w : warnings) out << "  warning: " << w << "\n";
  return out.str();
}

}  // namespace voxcap

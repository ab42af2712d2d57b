#include "voxcap/calib/synthetic_session.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>

#include "detail.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/calib/board_renderer.h"

namespace fs = std::filesystem;

namespace voxcap {
namespace {

using calib_detail::compose;

// The board's outline (with its border) inside the image, `margin` px from the edges?
bool boardInView(const Camera& cam, const BoardSpec& spec, const Rigid3d& world_from_board,
                 double margin) {
  const cv::Rect2d o = spec.outline();
  for (const Eigen::Vector3d& c :
       {Eigen::Vector3d(o.x, o.y, 0), Eigen::Vector3d(o.x + o.width, o.y, 0),
        Eigen::Vector3d(o.x, o.y + o.height, 0),
        Eigen::Vector3d(o.x + o.width, o.y + o.height, 0)}) {
    const auto p = cam.project(world_from_board * c);
    if (!p || p->x() < margin || p->y() < margin || p->x() > cam.width - margin ||
        p->y() > cam.height - margin)
      return false;
  }
  return true;
}

Eigen::Matrix3d rotationXYZ(double ax, double ay, double az) {
  return (Eigen::AngleAxisd(az, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ay, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(ax, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

void writeSyntheticSession(const Rig& rig, const BoardSpec& spec, const std::string& dir,
                           int views_per_camera, unsigned seed, int shared_views) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const fs::path root(dir);
  const cv::Rect2d outline = spec.outline();
  const Eigen::Vector3d centre_on_board(outline.x + outline.width / 2,
                                        outline.y + outline.height / 2, 0);
  char name[64];
  // Intrinsics: the board held in front of each camera, tilted, all over the image as a careful
  // user does it: the views go round a 3 x 3 grid of image regions, the corners included, the
  // board moved in towards the middle until it fits in the image.
  for (const Camera& cam : rig.cameras) {
    const Rigid3d world_from_cam = cam.cam_from_world.inverse();
    for (int v = 0; v < views_per_camera; ++v) {
      const double cell_x = (v % 3) / 2.0, cell_y = ((v / 3) % 3) / 2.0;  // 0, 0.5, 1
      const double depth = 2.2 + 1.6 * u(rng);
      for (int attempt = 0; attempt < 200; ++attempt) {
        const double reach = std::max(0.05, 0.42 - 0.002 * attempt);
        const Eigen::Vector2d px(
            cam.width * (0.5 + reach * (2 * cell_x - 1) + 0.04 * (u(rng) - 0.5)),
            cam.height * (0.5 + reach * (2 * cell_y - 1) + 0.04 * (u(rng) - 0.5)));
        const Eigen::Vector2d xn = cam.undistortPixel(px);
        Rigid3d cam_from_board;
        cam_from_board.rotation =
            rotationXYZ((u(rng) - 0.5) * 1.4, (u(rng) - 0.5) * 1.4, (u(rng) - 0.5) * 0.8);
        cam_from_board.translation = Eigen::Vector3d(xn.x(), xn.y(), 1.0) * depth -
                                     cam_from_board.rotation * centre_on_board;
        const Rigid3d world_from_board = compose(world_from_cam, cam_from_board);
        if (!boardInView(cam, spec, world_from_board, 4)) continue;
        std::snprintf(name, sizeof(name), "view_%02d.png", v);
        writeImageFile((root / "intrinsics" / cam.name / name).string(),
                       renderBoard(cam, spec, world_from_board));
        break;
      }
    }
  }
  // The floor: the board face up with its first corner at the world origin, x along world x.
  Rigid3d floor;
  floor.rotation = Eigen::Vector3d(1, -1, -1).asDiagonal();
  for (const Camera& cam : rig.cameras)
    writeImageFile((root / "floor" / (cam.name + ".png")).string(), renderBoard(cam, spec, floor));
  // Shared views: the board upright near the middle of the volume, facing two neighbouring cameras.
  const int n = static_cast<int>(rig.cameras.size());
  for (int v = 0; v < shared_views && n > 1; ++v) {
    const Camera& a = rig.cameras[v % n];
    const Camera& b = rig.cameras[(v + 1) % n];
    const Eigen::Vector3d middle(0.6 * (u(rng) - 0.5), 0.6 * (u(rng) - 0.5), 1.0 + 0.4 * u(rng));
    Eigen::Vector3d towards = 0.5 * (a.centre() + b.centre()) - middle;
    towards.z() = 0;
    towards.normalize();
    Rigid3d board;
    const Eigen::Vector3d z = -towards, y = -Eigen::Vector3d::UnitZ(), x = y.cross(z);
    board.rotation.col(0) = x;
    board.rotation.col(1) = y;
    board.rotation.col(2) = z;
    board.translation = middle - board.rotation * centre_on_board;
    std::snprintf(name, sizeof(name), "view_%02d", v);
    for (const Camera& cam : rig.cameras)
      if (boardInView(cam, spec, board, 1) &&
          (board.inverse() * cam.centre()).z() < 0)  // in view, from the front
        writeImageFile((root / "views" / name / (cam.name + ".png")).string(),
                       renderBoard(cam, spec, board));
  }
}

}  // namespace voxcap

#include "voxcap/calib/board_renderer.h"

#include <algorithm>
#include <cmath>

namespace voxcap {

cv::Mat renderBoard(const Camera& cam, const BoardSpec& spec, const Rigid3d& world_from_board,
                    int supersample) {
  cv::Mat img(cam.height, cam.width, CV_8UC1);
  // A soft vertical gradient, so the background is not flat.
  for (int y = 0; y < img.rows; ++y) img.row(y).setTo(90 + 40 * y / std::max(1, img.rows - 1));
  const double s = spec.square_m;
  const cv::Rect2d o = spec.outline();
  const double x0 = o.x, y0 = o.y, x1 = o.x + o.width, y1 = o.y + o.height;
  // The board as printed (boardImage): square edges fall on texel edges, so they are exact.
  const int pps = 100;
  const cv::Mat texture = boardImage(spec, pps);
  auto shade = [&](double bx, double by) -> double {
    const int tx =
        std::clamp(static_cast<int>(std::floor((bx - x0) / s * pps)), 0, texture.cols - 1);
    const int ty =
        std::clamp(static_cast<int>(std::floor((by - y0) / s * pps)), 0, texture.rows - 1);
    return texture.at<uchar>(ty, tx) ? 235 : 20;
  };
  // Only pixels near the board's image are cast: its outline projected (with a margin for
  // distortion).
  const Rigid3d board_from_world = world_from_board.inverse();
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  const int steps = 16;
  for (int i = 0; i <= steps; ++i)
    for (int j = 0; j <= steps; ++j) {
      const Eigen::Vector3d p = world_from_board * Eigen::Vector3d(x0 + (x1 - x0) * i / steps,
                                                                   y0 + (y1 - y0) * j / steps, 0);
      if (const auto px = cam.project(p)) {
        u0 = std::min(u0, px->x()), v0 = std::min(v0, px->y());
        u1 = std::max(u1, px->x()), v1 = std::max(v1, px->y());
      }
    }
  if (u1 < u0) return img;
  const int xa = std::max(0, static_cast<int>(u0) - 3),
            xb = std::min(cam.width - 1, static_cast<int>(u1) + 3);
  const int ya = std::max(0, static_cast<int>(v0) - 3),
            yb = std::min(cam.height - 1, static_cast<int>(v1) + 3);
  const Eigen::Vector3d origin = board_from_world * cam.centre();
  for (int y = ya; y <= yb; ++y)
    for (int x = xa; x <= xb; ++x) {
      double sum = 0;
      int board_hits = 0;
      for (int sy = 0; sy < supersample; ++sy)
        for (int sx = 0; sx < supersample; ++sx) {
          const Ray r =
              cam.ray({x - 0.5 + (sx + 0.5) / supersample, y - 0.5 + (sy + 0.5) / supersample});
          const Eigen::Vector3d d = board_from_world.rotation * r.direction;
          if (std::abs(d.z()) < 1e-12) continue;
          const double t = -origin.z() / d.z();
          if (t <= 0) continue;
          const double bx = origin.x() + t * d.x(), by = origin.y() + t * d.y();
          if (bx < x0 || by < y0 || bx > x1 || by > y1) continue;
          ++board_hits;
          if (d.z() <= 0) {  // the camera is behind the board: its plain back
            sum += 150;
            continue;
          }
          sum += shade(bx, by);
        }
      if (board_hits == 0) continue;
      const int n = supersample * supersample;
      const double bg = img.at<uchar>(y, x);
      img.at<uchar>(y, x) = cv::saturate_cast<uchar>((sum + (n - board_hits) * bg) / n);
    }
  return img;
}

}  // namespace voxcap

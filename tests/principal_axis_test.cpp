#include <catch2/catch.hpp>
#include <cmath>

#include "voxcap/core/principal_axis.h"

using namespace voxcap;

TEST_CASE("the principal axis of a rotated rectangle of points is its long side, with its spreads",
          "[core]") {
  // A 0.20 x 0.08 m grid of points every centimetre, turned 30 degrees and moved: along its long
  // side the mean squared distance of n evenly spaced points h apart is h^2 (n^2 - 1) / 12.
  const double turn = 30 * M_PI / 180;
  const Eigen::Vector2d u(std::cos(turn), std::sin(turn)), v(-u.y(), u.x()), centre(1.0, -2.0);
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 21; ++i)
    for (int j = 0; j < 9; ++j)
      points.push_back(centre + (0.01 * i - 0.10) * u + (0.01 * j - 0.04) * v);
  const PrincipalAxis2d a = principalAxis(points);
  CHECK((a.mean - centre).norm() < 1e-9);
  CHECK(std::abs(a.axis.dot(u)) == Approx(1.0).margin(1e-9));
  CHECK(a.along == Approx(1e-4 * (21 * 21 - 1) / 12.0));
  CHECK(a.across == Approx(1e-4 * (9 * 9 - 1) / 12.0));
}

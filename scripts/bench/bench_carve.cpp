// Carving benchmark: ms per frame for the look-up table build, carving and voxel classification at
// 2 cm and 1 cm, 4 cameras of 656x490 around a 3 x 3 m area, one core, next to the naive carver
// (every voxel through the full camera model, every frame) measured in the same run.
// The subject is a person-sized union of spheres and cylinders rendered by ray casting.

#include <chrono>
#include <cstdio>
#include <functional>

#include "scene.h"
#include "voxcap/carving/carver.h"
#include "voxcap/voxel_classes/voxel_classifier.h"

using namespace voxcap;
using Clock = std::chrono::steady_clock;

namespace {

double msOf(const std::function<void()>& f, int repeats) {
  f();  // warm up
  const auto t0 = Clock::now();
  for (int i = 0; i < repeats; ++i) f();
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / repeats;
}

test::Scene person() {
  using test::Sphere;
  using test::VerticalCylinder;
  return {std::make_shared<Sphere>(Eigen::Vector3d(0.2, 0.1, 1.62), 0.10),
          std::make_shared<VerticalCylinder>(Eigen::Vector2d(0.2, 0.1), 0.15, 0.95, 1.50),
          std::make_shared<VerticalCylinder>(Eigen::Vector2d(0.0, 0.1), 0.045, 0.85, 1.45),
          std::make_shared<VerticalCylinder>(Eigen::Vector2d(0.4, 0.1), 0.045, 0.85, 1.45),
          std::make_shared<VerticalCylinder>(Eigen::Vector2d(0.11, 0.1), 0.07, 0.05, 0.95),
          std::make_shared<VerticalCylinder>(Eigen::Vector2d(0.29, 0.1), 0.07, 0.05, 0.95)};
}

}  // namespace

int main() {
  Rig rig = test::ringRig(4, 4.0, 2.0, 656, 490, true);
  rig.volume = Box3d{{-1.5, -1.5, 0.0}, {1.5, 1.5, 2.2}};
  std::vector<cv::Mat> masks;
  for (const Camera& cam : rig.cameras) masks.push_back(test::renderMask(cam, person()));
  std::printf("voxcap carving benchmark: 4 cameras 656x490, volume 3 x 3 x 2.2 m, one core\n\n");
  std::printf("%-6s %10s %12s %12s %12s %14s %14s %10s\n", "voxel", "voxels", "table [ms]",
              "carve [ms]", "naive [ms]", "classify [ms]", "kd-tree [ms]", "naive/lut");
  for (double size : {0.02, 0.01}) {
    const VoxelGrid grid(*rig.volume, size);
    LookupTable table;
    const double build_ms = msOf([&] { table = LookupTable::build(rig, grid); }, 1);
    LabelledCloud::Ptr cloud(new LabelledCloud);
    const double carve_ms =
        msOf([&] { Carver(table).carve(masks, {}, 0, *cloud); }, size > 0.015 ? 200 : 50);
    LabelledCloud naive;
    const double naive_ms = msOf([&] { carveNaive(rig, grid, masks, 0, naive); }, 1);
    LabelledCloud classified;
    VoxelClassifier classifier;
    classifier.setInputCloud(cloud);
    classifier.setGrid(grid);
    const double classify_ms = msOf([&] { classifier.filter(classified); }, 50);
    classifier.setSearch(NeighbourSearch::KdTree);
    const double kd_ms = msOf([&] { classifier.filter(classified); }, 3);
    std::printf("%4.0f cm %10lld %12.1f %12.2f %12.1f %14.2f %14.1f %9.0fx\n", size * 100,
                static_cast<long long>(grid.voxelCount()), build_ms, carve_ms, naive_ms,
                classify_ms, kd_ms, naive_ms / carve_ms);
    std::printf(
        "       %zu voxels kept (naive: %zu); carve + classify %.2f ms per frame (target at 2 cm: "
        "< 5 ms)\n",
        cloud->size(), naive.size(), carve_ms + classify_ms);
  }
  return 0;
}

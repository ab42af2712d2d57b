#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <set>
#include <opencv2/calib3d.hpp>
#include <tuple>

#include "builtin_stages.h"
#include "scene.h"
#include "voxcap/carving/carver.h"
#include "voxcap/carving/components.h"
#include "voxcap/carving/sfs_stage.h"
#include "voxcap/io/cloud_io.h"
#include "voxcap/pipeline/dump_writer.h"

using namespace voxcap;

namespace {

// Cameras spread over a sphere around (0, 0, 1) (a Fibonacci lattice), so that the visual hull of a
// convex shape is close to the shape itself.
Rig domeRig(int n, int size = 320) {
  Rig rig;
  const Eigen::Vector3d target(0, 0, 1);
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double a = i * M_PI * (3.0 - std::sqrt(5.0));
    const Eigen::Vector3d dir(std::sqrt(1 - z * z) * std::cos(a),
                              std::sqrt(1 - z * z) * std::sin(a), z);
    // Avoid a camera looking straight down the world Z axis (its "right" vector is undefined).
    const Eigen::Vector3d d =
        std::fabs(dir.z()) > 0.99 ? Eigen::Vector3d(0.14, 0, dir.z()).normalized() : dir;
    rig.cameras.push_back(test::lookAtCamera("C" + std::to_string(i), target + 3.0 * d, target,
                                             1.1 * size, size, size));
  }
  return rig;
}

std::vector<cv::Mat> render(const Rig& rig, const test::Scene& scene) {
  std::vector<cv::Mat> masks;
  for (const Camera& cam : rig.cameras) masks.push_back(test::renderMask(cam, scene));
  return masks;
}

// Every voxel whose whole cube lies inside `shape` is in `cloud`.
bool keepsInterior(const LabelledCloud& cloud, const VoxelGrid& grid, const test::Shape& shape,
                   int* count) {
  std::set<std::tuple<int, int, int>> kept;
  for (const VoxelPoint& p : cloud)
    kept.emplace(static_cast<int>(std::floor((p.x - grid.origin().x()) / grid.voxelSize())),
                 static_cast<int>(std::floor((p.y - grid.origin().y()) / grid.voxelSize())),
                 static_cast<int>(std::floor((p.z - grid.origin().z()) / grid.voxelSize())));
  const double h = grid.voxelSize() / 2;
  *count = 0;
  for (int k = 0; k < grid.nz(); ++k)
    for (int j = 0; j < grid.ny(); ++j)
      for (int i = 0; i < grid.nx(); ++i) {
        const Eigen::Vector3d c = grid.centre(i, j, k);
        bool inside = true;
        for (int corner = 0; corner < 8 && inside; ++corner)
          inside = shape.contains(
              c + Eigen::Vector3d(corner & 1 ? h : -h, corner & 2 ? h : -h, corner & 4 ? h : -h));
        if (!inside) continue;
        ++*count;
        if (!kept.count({i, j, k})) return false;
      }
  return true;
}

}  // namespace

TEST_CASE("a carved sphere has the analytic volume at 1 cm and keeps every inside voxel",
          "[carving]") {
  const Rig rig = domeRig(16);
  const test::Sphere sphere({0.02, -0.03, 1.0}, 0.30);
  const test::Scene scene{std::make_shared<test::Sphere>(sphere)};
  const VoxelGrid grid(Box3d{{-0.4, -0.4, 0.6}, {0.4, 0.4, 1.4}}, 0.01);
  const LookupTable table = LookupTable::build(rig, grid);
  LabelledCloud cloud;
  CarveStats stats;
  Carver(table).carve(render(rig, scene), {}, 0, cloud, &stats);
  const double volume = cloud.size() * std::pow(0.01, 3);
  const double truth = 4.0 / 3.0 * M_PI * std::pow(0.30, 3);
  INFO("carved " << volume << " m^3, analytic " << truth);
  CHECK(std::fabs(volume - truth) / truth < 0.04);
  CHECK(volume >= truth * 0.99);  // a visual hull contains the shape
  int inside = 0;
  CHECK(keepsInterior(cloud, grid, sphere, &inside));
  CHECK(inside > 50000);
  // The coarse-to-fine pass decided most blocks without looking at voxels.
  CHECK(stats.blocks_empty + stats.blocks_full > stats.blocks_refined);
}

TEST_CASE("a carved cylinder has the analytic volume at 1 cm", "[carving]") {
  const Rig rig = domeRig(16);
  const test::VerticalCylinder cyl({0.0, 0.0}, 0.15, 0.6, 1.4);
  const test::Scene scene{std::make_shared<test::VerticalCylinder>(cyl)};
  const VoxelGrid grid(Box3d{{-0.3, -0.3, 0.5}, {0.3, 0.3, 1.5}}, 0.01);
  LabelledCloud cloud;
  Carver(LookupTable::build(rig, grid)).carve(render(rig, scene), {}, 0, cloud);
  const double volume = cloud.size() * std::pow(0.01, 3);
  const double truth = M_PI * 0.15 * 0.15 * 0.8;
  INFO("carved " << volume << " m^3, analytic " << truth);
  CHECK(std::fabs(volume - truth) / truth < 0.05);
  int inside = 0;
  CHECK(keepsInterior(cloud, grid, cyl, &inside));
}

TEST_CASE("the look-up table carver agrees with projecting every voxel, lens distortion included",
          "[carving]") {
  const Rig rig = test::ringRig(4, 3.5, 2.0, 328, 245, /*distort=*/true);
  const test::Scene scene{
      std::make_shared<test::Sphere>(Eigen::Vector3d(0.1, 0, 1.1), 0.25),
      std::make_shared<test::VerticalCylinder>(Eigen::Vector2d(-0.1, 0.05), 0.12, 0.1, 1.0)};
  const VoxelGrid grid(Box3d{{-0.6, -0.6, 0.0}, {0.6, 0.6, 1.6}}, 0.02);
  const auto masks = render(rig, scene);
  for (int min_views : {0, 3}) {
    LabelledCloud fast, slow;
    Carver(LookupTable::build(rig, grid)).carve(masks, {}, min_views, fast);
    carveNaive(rig, grid, masks, min_views, slow);
    auto key = [](const VoxelPoint& p) {
      return std::make_tuple(std::lround(p.x * 1000), std::lround(p.y * 1000),
                             std::lround(p.z * 1000));
    };
    std::set<std::tuple<long, long, long>> a, b;
    for (const auto& p : fast) a.insert(key(p));
    for (const auto& p : slow) b.insert(key(p));
    CHECK(a.size() > 1000);
    CHECK(a == b);
  }
}

TEST_CASE("labelled carving gives each part's voxels its label", "[carving]") {
  const Rig rig = test::ringRig(4, 3.5, 1.0, 320, 240);
  const test::Sphere head({0, 0, 1.45}, 0.15, 1), body({0, 0, 0.9}, 0.3, 2);
  const test::Scene scene{std::make_shared<test::Sphere>(head),
                          std::make_shared<test::Sphere>(body)};
  std::vector<cv::Mat> masks, labels;
  for (const Camera& cam : rig.cameras) {
    masks.push_back(test::renderMask(cam, scene));
    labels.push_back(test::renderLabels(cam, scene));
  }
  const VoxelGrid grid(Box3d{{-0.4, -0.4, 0.5}, {0.4, 0.4, 1.7}}, 0.02);
  LabelledCloud cloud;
  Carver(LookupTable::build(rig, grid)).carve(masks, labels, 0, cloud);
  int in_head = 0, in_body = 0, wrong = 0;
  for (const VoxelPoint& p : cloud) {
    const Eigen::Vector3d x(p.x, p.y, p.z);
    if (head.contains(x)) ++in_head, wrong += p.label != 1;
    if (body.contains(x)) ++in_body, wrong += p.label != 2;
  }
  CHECK(in_head > 300);
  CHECK(in_body > 3000);
  CHECK(wrong == 0);
}

TEST_CASE("a dropped camera is left out and min_views survives one bad silhouette", "[carving]") {
  const Rig rig = test::ringRig(4, 3.5, 2.0, 320, 240);
  const test::Scene scene{std::make_shared<test::Sphere>(Eigen::Vector3d(0, 0, 1), 0.3)};
  const VoxelGrid grid(Box3d{{-0.5, -0.5, 0.4}, {0.5, 0.5, 1.6}}, 0.02);
  const LookupTable table = LookupTable::build(rig, grid);
  auto masks = render(rig, scene);
  LabelledCloud all, dropped, blank_strict, blank_tolerant;
  Carver(table).carve(masks, {}, 0, all);

  auto missing = masks;
  missing[2] = cv::Mat();  // no frame from this camera
  CarveStats st;
  Carver(table).carve(missing, {}, 0, dropped, &st);
  CHECK(st.cameras_used == 3);
  CHECK(dropped.size() >= all.size());  // fewer cameras carve less away, never everything
  CHECK(dropped.size() < 2 * all.size());

  auto blank = masks;
  blank[1].setTo(0);  // one camera's silhouette lost the person
  Carver(table).carve(blank, {}, 0, blank_strict);
  CHECK(blank_strict.empty());
  Carver(table).carve(blank, {}, 3, blank_tolerant);
  CHECK(blank_tolerant.size() >= all.size());
  CHECK(blank_tolerant.size() < 2 * all.size());

  CHECK(viewsRequired(0, 4) == 4);
  CHECK(viewsRequired(3, 4) == 3);
  CHECK(viewsRequired(3, 2) == 2);
}

TEST_CASE("the look-up table is cached on disk keyed by rig and grid", "[carving]") {
  test::TempDir dir;
  Rig rig = test::ringRig(3, 3.5, 2.0, 200, 150);
  const VoxelGrid grid(Box3d{{-0.5, -0.5, 0.0}, {0.5, 0.5, 1.0}}, 0.04);
  bool loaded = true;
  const LookupTable a = LookupTable::loadOrBuild(rig, grid, dir.path(), &loaded);
  CHECK_FALSE(loaded);
  const LookupTable b = LookupTable::loadOrBuild(rig, grid, dir.path(), &loaded);
  CHECK(loaded);
  for (int c = 0; c < 3; ++c)
    for (int blk = 0; blk < grid.blockCount(); blk += 7)
      for (int v = 0; v < LookupTable::kVoxelsPerBlock; v += 13)
        CHECK(a.pixel(c, blk, v) == b.pixel(c, blk, v));
  rig.cameras[0].K(0, 0) += 1.0;
  CHECK(LookupTable::key(rig, grid) !=
        LookupTable::key(test::ringRig(3, 3.5, 2.0, 200, 150), grid));
  LookupTable::loadOrBuild(rig, grid, dir.path(), &loaded);
  CHECK_FALSE(loaded);
}

TEST_CASE("the capture volume comes from rig.yaml or from what every camera sees", "[carving]") {
  Rig rig = test::ringRig(4, 3.5, 2.0, 656, 490);
  const Box3d seen = captureVolume(rig);
  CHECK(seen.min.z() >= 0.0);
  CHECK(seen.max.z() <= 2.5);
  CHECK(seen.min.x() < -0.5);
  CHECK(seen.max.x() > 0.5);
  rig.volume = Box3d{{-1, -1, 0}, {1, 1, 2}};
  CHECK(captureVolume(rig).max.x() == 1.0);
}

TEST_CASE("carve.sfs carves labelled silhouettes and its PCD dump reloads with labels",
          "[carving]") {
  test::TempDir dir;
  Rig rig = test::ringRig(4, 3.5, 1.0, 240, 180);
  rig.volume = Box3d{{-0.5, -0.5, 0.4}, {0.5, 0.5, 1.7}};
  const test::Scene scene{std::make_shared<test::Sphere>(Eigen::Vector3d(0, 0, 1.45), 0.15, 1),
                          std::make_shared<test::Sphere>(Eigen::Vector3d(0, 0, 0.9), 0.3, 2)};
  SilhouetteSet sil;
  sil.frame = 7;
  for (const Camera& cam : rig.cameras) {
    sil.masks.push_back(test::renderMask(cam, scene));
    sil.labels.push_back(test::renderLabels(cam, scene));
  }
  auto stage = builtinStages().create("carve.sfs");
  stage->options().set("voxel_size", "0.03");
  StageContext ctx;
  ctx.rig = rig;
  ctx.cache_dir = dir.file("cache");
  stage->initialize(ctx);
  // A frame set is needed for the context only.
  test::writeDataset(dir.file("ds"), rig, {});
  FrameContext frame(Dataset::open(dir.file("ds"))->frame(0));
  const Payload out = stage->process(sil, frame);
  const CloudPayload& cloud = std::get<CloudPayload>(out);
  REQUIRE(cloud.cloud->size() > 100);
  CHECK(cloud.voxelSize() == 0.03);
  const auto files = writeDump(out, dir.file("dumps"));
  REQUIRE(files.size() == 1);
  CHECK(files[0] == dir.file("dumps/000007.pcd"));
  const LabelledCloud back = loadPcd(files[0]);
  REQUIRE(back.size() == cloud.cloud->size());
  std::set<std::uint32_t> labels;
  for (std::size_t i = 0; i < back.size(); ++i) {
    CHECK(back[i].label == (*cloud.cloud)[i].label);
    labels.insert(back[i].label);
  }
  CHECK(labels == std::set<std::uint32_t>{1, 2});
  stage->options().set("voxel_size", "0");
  CHECK_THROWS_WITH(stage->initialize(ctx), Catch::Contains("option 'voxel_size' must be > 0"));
}

TEST_CASE(
    "largestComponent keeps the biggest 26-connected blob of voxels on the carver's half-offset "
    "grid, and componentIds names each voxel's",
    "[carving]") {
  // Centres half a cell off the multiples of 2 cm, as the carver writes them (-1.59, -1.57, ...).
  const double size = 0.02;
  LabelledCloud cloud;
  auto add = [&](int i, int j, int k, std::uint32_t label) {
    VoxelPoint v;
    v.x = static_cast<float>((i + 0.5) * size), v.y = static_cast<float>((j + 0.5) * size),
    v.z = static_cast<float>((k + 0.5) * size);
    v.label = label;
    cloud.push_back(v);
  };
  // The subject: a 5x5x5 block from cell -3 (where rounding p / size gives -3, -1, 0, ...:
  // neighbours two apart) and a diagonal chain that touches it only at corners.
  for (int i = -3; i < 2; ++i)
    for (int j = -3; j < 2; ++j)
      for (int k = 0; k < 5; ++k) add(i, j, k, 2);
  for (int d = 1; d <= 4; ++d) add(1 + d, 1 + d, 4 + d, 5);
  // A phantom island: 3x3x3, three empty cells away.
  for (int i = 5; i < 8; ++i)
    for (int j = -3; j < 0; ++j)
      for (int k = 0; k < 3; ++k) add(i, j, k, 9);
  const LabelledCloud kept = largestComponent(cloud, test::gridOf(cloud, size));
  CHECK(kept.size() == 125 + 4);
  CHECK(std::none_of(kept.begin(), kept.end(), [](const VoxelPoint& v) { return v.label == 9; }));
  CHECK(std::count_if(kept.begin(), kept.end(), [](const VoxelPoint& v) { return v.label == 5; }) ==
        4);
  CHECK(largestComponent(LabelledCloud(), test::gridOf(cloud, size)).empty());
  // Every voxel's island: the block with its chain, and the phantom.
  std::vector<int> sizes;
  const std::vector<int> island = componentIds(cloud, test::gridOf(cloud, size), &sizes);
  REQUIRE(island.size() == cloud.size());
  REQUIRE(sizes.size() == 2);
  CHECK(sizes[island.front()] == 125 + 4);
  CHECK(sizes[island.back()] == 27);
  int misplaced = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    misplaced += (island[i] == island.back()) != (cloud[i].label == 9);
  CHECK(misplaced == 0);
}

TEST_CASE(
    "the look-up table rasterises as cv::projectPoints rounded to the nearest pixel (the dataset "
    "spec's K)",
    "[carving]") {
  // A distorted camera whose principal point is not on a pixel centre nor half way between two.
  Rig rig = test::ringRig(2, 3.0, 1.6, 640, 480, true);
  for (Camera& cam : rig.cameras) {
    cam.K(0, 2) = 319.37;
    cam.K(1, 2) = 241.81;
  }
  const VoxelGrid grid(Box3d{{-0.4, -0.4, 0.6}, {0.4, 0.4, 1.4}}, 0.03);
  const LookupTable table = LookupTable::build(rig, grid);
  int compared = 0;
  for (int c = 0; c < static_cast<int>(rig.cameras.size()); ++c) {
    const Camera& cam = rig.cameras[c];
    cv::Matx33d K;
    cv::Mat R(3, 3, CV_64F), rvec, tvec(3, 1, CV_64F), dist(1, 5, CV_64F);
    for (int i = 0; i < 3; ++i) {
      tvec.at<double>(i) = cam.cam_from_world.translation[i];
      for (int j = 0; j < 3; ++j)
        K(i, j) = cam.K(i, j), R.at<double>(i, j) = cam.cam_from_world.rotation(i, j);
    }
    for (int i = 0; i < 5; ++i) dist.at<double>(i) = cam.dist[i];
    cv::Rodrigues(R, rvec);
    for (int b = 0; b < grid.blockCount(); b += 7)
      for (int v = 0; v < LookupTable::kVoxelsPerBlock; v += 13) {
        int i, j, k;
        grid.voxelOfBlock(b, v, i, j, k);
        const Eigen::Vector3d p = grid.centre(i, j, k);
        std::vector<cv::Point2d> px;
        cv::projectPoints(std::vector<cv::Point3d>{{p.x(), p.y(), p.z()}}, rvec, tvec, K, dist, px);
        const int x = static_cast<int>(std::lround(px[0].x)),
                  y = static_cast<int>(std::lround(px[0].y));
        // Points within 1e-6 px of a pixel edge may go either way.
        if (std::abs(std::abs(px[0].x - std::floor(px[0].x)) - 0.5) < 1e-6 ||
            std::abs(std::abs(px[0].y - std::floor(px[0].y)) - 0.5) < 1e-6)
          continue;
        const bool inside = x >= 0 && y >= 0 && x < cam.width && y < cam.height;
        CAPTURE(c, px[0].x, px[0].y);
        CHECK(table.pixel(c, b, v) == (inside ? y * cam.width + x : -1));
        ++compared;
      }
  }
  CHECK(compared > 100);
}

TEST_CASE("a one-pixel silhouette carves the voxels that project nearest that pixel's centre",
          "[carving]") {
  // The mask rasterised by the same rule: a voxel projecting 0.4 px from a lit pixel's centre is
  // kept, one 0.6 px from it is not (it lies in the neighbouring pixel).
  Rig rig = test::ringRig(1, 3.0, 1.6, 640, 480, false);
  rig.cameras[0].K(0, 2) = 320.25;
  const VoxelGrid grid(Box3d{{-0.3, -0.3, 0.7}, {0.3, 0.3, 1.3}}, 0.02);
  const LookupTable table = LookupTable::build(rig, grid);
  const Camera& cam = rig.cameras[0];
  int kept_near = 0, kept_far = 0, near = 0, far = 0;
  for (int b = 0; b < grid.blockCount(); ++b)
    for (int v = 0; v < LookupTable::kVoxelsPerBlock; ++v) {
      int i, j, k;
      grid.voxelOfBlock(b, v, i, j, k);
      const auto p = cam.project(grid.centre(i, j, k));
      if (!p) continue;
      const double dx = p->x() - 320, dy = p->y() - 240;
      const int pixel = table.pixel(0, b, v);
      if (std::abs(dx) < 0.4 && std::abs(dy) < 0.4)
        ++near, kept_near += pixel == 240 * cam.width + 320;
      if (std::abs(dx) > 0.6 && std::abs(dx) < 1.4 && std::abs(dy) < 0.4)
        ++far, kept_far += pixel == 240 * cam.width + 320;
    }
  REQUIRE(near > 0);
  REQUIRE(far > 0);
  CHECK(kept_near == near);
  CHECK(kept_far == 0);
}

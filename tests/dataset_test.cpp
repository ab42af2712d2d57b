#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "scene.h"
#include "voxcap/core/error.h"
#include "voxcap/io/dataset.h"

using namespace voxcap;
namespace fs = std::filesystem;

namespace {
// Three cameras, four frames of a sphere; camera C2 drops frame 1.
std::string makeDataset(const test::TempDir& dir) {
  Rig rig = test::ringRig(3, 4.0, 2.0, 160, 120);
  test::Scene scene{std::make_shared<test::Sphere>(Eigen::Vector3d(0, 0, 1), 0.3)};
  std::vector<std::vector<cv::Mat>> masks(4);
  for (int f = 0; f < 4; ++f)
    for (const Camera& cam : rig.cameras) masks[f].push_back(test::renderMask(cam, scene));
  masks[1][1] = cv::Mat();
  const std::string path = dir.file("ds");
  test::writeDataset(path, rig, masks);
  return path;
}
}  // namespace

TEST_CASE("a dataset opens and its frames load lazily", "[dataset]") {
  test::TempDir dir;
  auto ds = Dataset::open(makeDataset(dir));
  CHECK(ds->frameCount() == 4);
  CHECK(ds->rig().cameras.size() == 3);
  const FrameSet f = ds->frame(0);
  for (int c = 0; c < 3; ++c) {
    REQUIRE_FALSE(f.silhouette(c).empty());
    CHECK(f.silhouette(c).cols == 160);
    CHECK(cv::countNonZero(f.silhouette(c)) > 100);
    CHECK(f.image(c).empty());  // no colour frames in this dataset
  }
  CHECK(f.problems().empty());
  CHECK_FALSE(ds->hasTruth());
}

TEST_CASE("a dropped camera frame is reported and the other cameras remain", "[dataset]") {
  test::TempDir dir;
  auto ds = Dataset::open(makeDataset(dir));
  const FrameSet f = ds->frame(1);
  CHECK_FALSE(f.silhouette(0).empty());
  CHECK(f.silhouette(1).empty());
  CHECK_FALSE(f.silhouette(2).empty());
  REQUIRE(f.problems().size() == 1);
  CHECK_THAT(f.problem(1),
             Catch::Contains("C2/silhouette/000001.png") && Catch::Contains("missing"));
}

TEST_CASE("wrong-size and corrupt frames are reported, not fatal", "[dataset]") {
  test::TempDir dir;
  const std::string path = makeDataset(dir);
  cv::imwrite(path + "/C1/silhouette/000002.png", cv::Mat(50, 60, CV_8UC1, cv::Scalar(0)));
  {
    std::ofstream(path + "/C3/silhouette/000002.png", std::ios::binary | std::ios::trunc)
        << "\x89PNG\r\n garbage";
  }
  auto ds = Dataset::open(path);
  const FrameSet f = ds->frame(2);
  CHECK(f.silhouette(0).empty());
  CHECK_THAT(f.problem(0), Catch::Contains("image is 60x50 but rig.yaml says 160x120"));
  CHECK(f.silhouette(2).empty());
  CHECK_THAT(f.problem(2), Catch::Contains("000002.png") && Catch::Contains("corrupt"));
  CHECK_FALSE(f.silhouette(1).empty());

  // A truncated PNG (a copy cut short, as a full disk leaves it) and a corrupt JPG colour image.
  {
    std::ifstream good(path + "/C2/silhouette/000003.png", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(good)), {});
    good.close();
    std::ofstream(path + "/C2/silhouette/000003.png", std::ios::binary | std::ios::trunc)
        << bytes.substr(0, bytes.size() / 2);
    fs::create_directories(path + "/C1/image");
    std::ofstream(path + "/C1/image/000003.jpg", std::ios::binary)
        << "\xff\xd8\xff\xe0 not really a JPEG";
  }
  const FrameSet f3 = ds->frame(3);
  CHECK(f3.silhouette(1).empty());
  CHECK_THAT(f3.problem(1), Catch::Contains("C2/silhouette/000003.png"));
  CHECK(f3.image(0).empty());
  CHECK_THAT(f3.problem(0), Catch::Contains("C1/image/000003.jpg"));
  CHECK_FALSE(f3.silhouette(0).empty());  // the camera's silhouette is still there
  CHECK_FALSE(f3.silhouette(2).empty());
}

TEST_CASE("opening fails clearly for a missing folder or camera folder", "[dataset]") {
  test::TempDir dir;
  CHECK_THROWS_WITH(Dataset::open(dir.file("none")), Catch::Contains("dataset folder not found"));
  const std::string path = makeDataset(dir);
  fs::remove_all(path + "/C3");
  CHECK_THROWS_WITH(Dataset::open(path), Catch::Contains("camera folder of 'C3'"));
}

TEST_CASE("frame file names have six digits", "[dataset]") {
  CHECK(frameFileName(12) == "000012.png");
  CHECK(frameFileName(123456, ".jpg") == "123456.jpg");
}

// The colour frames' looks (modules/synth/scene.h): the room's plate is the empty room, the subject
// wears the asked skin and clothes, and bad scene specs are named.

#include <catch2/catch.hpp>

#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "scene.h"
#include "voxcap/core/error.h"
#include "voxcap/io/dataset.h"
#include "voxcap/silhouette/background.h"
#include "voxcap/synth/generator.h"
#include "voxcap/synth/scene.h"

using namespace voxcap;

namespace {

// The mean grey level of `img` where `mask` is set (or unset).
double meanGrey(const cv::Mat& img, const cv::Mat& mask, bool inside) {
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  return cv::mean(grey, inside ? mask > 0 : mask == 0)[0];
}

// Two frames of the built-in walk with colour frames.
SynthOptions twoWalkFrames() {
  SynthOptions o;
  o.motion = "builtin:walk";
  o.frames = 2;
  o.images = true;
  return o;
}

}  // namespace

TEST_CASE("scene specs are parsed, and a bad one names the valid looks and keys", "[synth]") {
  CHECK_FALSE(parseScene("plain").room);
  const SceneOptions r = parseScene("room:skin=0.8,clothes=wall,shadow=0,noise=2,drift=0");
  CHECK(r.room);
  CHECK(r.skin == 0.8);
  CHECK(r.clothes == "wall");
  CHECK_FALSE(r.shadow);
  CHECK_THROWS_WITH(parseScene("studio"), Catch::Contains("valid: plain, room"));
  CHECK_THROWS_WITH(parseScene("room:tan=1"), Catch::Contains("valid: skin, clothes"));
  CHECK_THROWS_WITH(parseScene("room:skin=2"), Catch::Contains("skin=0"));
  CHECK_THROWS_WITH(parseScene("room:clothes=red"), Catch::Contains("dark, wall or bright"));
}

TEST_CASE("the room: its plate is the empty room, the subject's skin and shirt as asked",
          "[synth]") {
  test::TempDir dir;
  SynthOptions o = twoWalkFrames();
  auto render = [&](const std::string& scene, const std::string& name) {
    o.scene = scene;
    o.out = dir.file(name);
    generateDataset(o);
    return Dataset::open(o.out);
  };
  // No shadow, noise or drift: away from the subject the frame is the plate.
  const auto light = render("room:skin=0,clothes=dark,shadow=0,noise=0,drift=0", "light");
  std::string problem;
  const cv::Mat img = light->loadImage(0, 1, problem), mask = light->loadSilhouette(0, 1, problem);
  cv::Mat diff;
  cv::absdiff(img, light->background(0), diff);
  cv::Mat grey_diff;
  cv::cvtColor(diff, grey_diff, cv::COLOR_BGR2GRAY);
  double worst = 0;
  cv::minMaxLoc(grey_diff, nullptr, &worst, nullptr, nullptr, mask == 0);
  CHECK(worst <= 1.0);
  // The wall is light; the dark clothes are darker than it.
  CHECK(meanGrey(light->background(0), mask, false) > 90);
  CHECK(meanGrey(img, mask, true) < 0.5 * meanGrey(img, mask, false));

  // Dark skin is darker than light skin on the same body, the rest of the scene the same.
  const auto dark = render("room:skin=1,clothes=dark,shadow=0,noise=0,drift=0", "dark");
  const cv::Mat dark_img = dark->loadImage(0, 1, problem);
  CHECK(meanGrey(dark_img, mask, true) < meanGrey(img, mask, true));

  // A wall-coloured shirt has the wall's chromaticity at a lower brightness: a colour-only shadow
  // test takes much of the subject for shadow, and little of a bright shirt.
  auto shadow_like = [&](const std::string& clothes) {
    const auto d = render("room:skin=0,clothes=" + clothes + ",shadow=0,noise=0,drift=0", clothes);
    ForegroundOptions o;
    o.shadow_texture = false;
    cv::Mat shadows;
    subtractBackground(d->loadImage(0, 1, problem), d->background(0), o, &shadows);
    return static_cast<double>(cv::countNonZero(shadows & mask)) / cv::countNonZero(mask);
  };
  const double wall = shadow_like("wall"), bright = shadow_like("bright");
  INFO("subject pixels a colour-only shadow test calls shadow: wall-coloured shirt "
       << wall << ", bright " << bright);
  CHECK(wall > 0.25);
  CHECK(bright < 0.1);
}

TEST_CASE("the colour frames can be written as JPEG, the same frames as the PNGs within its loss",
          "[synth]") {
  test::TempDir dir;
  SynthOptions o = twoWalkFrames();
  o.scene = "room";
  o.out = dir.file("png");
  generateDataset(o);
  o.image_format = "jpg";
  o.out = dir.file("jpg");
  generateDataset(o);
  CHECK(std::filesystem::exists(dir.file("jpg") + "/C1/image/000001.jpg"));
  CHECK_FALSE(std::filesystem::exists(dir.file("jpg") + "/C1/image/000001.png"));
  std::string problem;
  const cv::Mat png = Dataset::open(dir.file("png"))->loadImage(0, 1, problem);
  const cv::Mat jpg = Dataset::open(dir.file("jpg"))->loadImage(0, 1, problem);
  REQUIRE(jpg.size() == png.size());
  cv::Mat diff;
  cv::absdiff(png, jpg, diff);
  const double mean = cv::mean(diff.reshape(1))[0];
  INFO("mean absolute difference " << mean << " grey levels");
  CHECK(mean > 0.0);  // lossy
  CHECK(mean < 4.0);
  o.image_format = "bmp";
  CHECK_THROWS_WITH(generateDataset(o), Catch::Contains("png or jpg"));
}

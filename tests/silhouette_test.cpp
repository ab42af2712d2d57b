// Silhouette extraction from colour frames (modules/silhouette): background models, shadow
// suppression, clean-up, and the `silhouette.extract` stage on `voxcap synth --images` frames whose
// true masks the generator rendered.

#include <catch2/catch.hpp>

#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "builtin_stages.h"
#include "scene.h"
#include "voxcap/io/dataset.h"
#include "voxcap/silhouette/background.h"
#include "voxcap/silhouette/extractor.h"
#include "voxcap/silhouette/mask_cleanup.h"
#include "voxcap/silhouette/mask_score.h"
#include "voxcap/synth/generator.h"

namespace fs = std::filesystem;
using namespace voxcap;

namespace {

cv::Mat texturedBackground(int w, int h) {
  cv::Mat bg(h, w, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(bg, cv::RNG::UNIFORM, 40, 220);
  cv::GaussianBlur(bg, bg, {7, 7}, 0);
  return bg;
}

// A silhouette.extract stage with `options`, initialised on the dataset in `dir`.
std::unique_ptr<Stage> extractStage(
    const std::string& dir, const std::vector<std::pair<std::string, std::string>>& options) {
  auto stage = builtinStages().create("silhouette.extract");
  for (const auto& [k, v] : options) stage->options().set(k, v);
  StageContext ctx;
  ctx.rig = Dataset::open(dir)->rig();
  ctx.dataset_dir = dir;
  stage->initialize(ctx);
  return stage;
}

// Mean IoU of the stage's silhouettes against the rendered masks of `truth_dir`, over `frames`.
struct IoUFigures {
  double mean = 0, min = 1;
  int camera_frames = 0;
};
IoUFigures extractAndCompare(const std::string& images_dir, const std::string& truth_dir,
                             int frames,
                             const std::vector<std::pair<std::string, std::string>>& options) {
  auto stage = extractStage(images_dir, options);
  auto dataset = Dataset::open(images_dir);
  auto truth = Dataset::open(truth_dir);
  IoUFigures fig;
  double sum = 0;
  for (int f = 0; f < frames; ++f) {
    FrameContext frame(dataset->frame(f));
    const Payload out = stage->process(frame.frames, frame);
    const auto& set = std::get<SilhouetteSet>(out);
    for (int c = 0; c < static_cast<int>(set.masks.size()); ++c) {
      std::string problem;
      const cv::Mat t = truth->loadSilhouette(c, f, problem);
      REQUIRE_FALSE(t.empty());
      REQUIRE_FALSE(set.masks[c].empty());
      const double iou = maskIoU(set.masks[c], t);
      sum += iou;
      fig.min = std::min(fig.min, iou);
      ++fig.camera_frames;
    }
  }
  fig.mean = sum / fig.camera_frames;
  return fig;
}

// The stage's masks (with `options`) scored against the dataset's own true masks, over frames
// [from, frames); a camera the stage leaves out counts as a missing mask.
MaskScoreSummary scoreExtraction(const std::string& dir, int from, int frames,
                                 const std::vector<std::pair<std::string, std::string>>& options) {
  auto stage = extractStage(dir, options);
  auto dataset = Dataset::open(dir);
  std::vector<MaskScoreRow> rows;
  int left_out = 0;
  for (int f = 0; f < frames; ++f) {
    FrameContext frame(dataset->frame(f));
    const Payload out = stage->process(frame.frames, frame);
    const auto& set = std::get<SilhouetteSet>(out);
    for (int c = 0; f >= from && c < static_cast<int>(set.masks.size()); ++c) {
      std::string problem;
      if (set.masks[c].empty())
        ++left_out;
      else
        rows.push_back({f, "", scoreMask(set.masks[c], dataset->loadSilhouette(c, f, problem))});
    }
  }
  return summariseMaskScores(rows, left_out);
}

}  // namespace

TEST_CASE("the median of frames is the background wherever the subject stays under half the time",
          "[silhouette]") {
  const cv::Mat bg = texturedBackground(80, 60);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 9; ++i) {
    cv::Mat f = bg.clone();
    cv::rectangle(f, cv::Rect(5 + 7 * i, 20, 10, 20), cv::Scalar(0, 0, 255),
                  cv::FILLED);  // a moving red block
    frames.push_back(f);
  }
  const cv::Mat median = medianBackground(frames);
  CHECK(cv::norm(median, bg, cv::NORM_INF) == 0);
  // Stand the block still for most frames and it becomes background, as it should.
  for (int i = 0; i < 6; ++i)
    cv::rectangle(frames[i], cv::Rect(30, 20, 10, 20), cv::Scalar(0, 0, 255), cv::FILLED);
  CHECK(medianBackground(frames).at<cv::Vec3b>(25, 35) == cv::Vec3b(0, 0, 255));
  CHECK(medianFrameIndices(100, 25, 10) == std::vector<int>{0, 10, 20, 30, 40, 50, 60, 70, 80, 90});
  CHECK_THROWS_WITH(medianBackground({bg, cv::Mat(10, 10, CV_8UC3)}),
                    Catch::Contains("differ in size"));
}

TEST_CASE("a cast shadow is told from the person by its chromaticity", "[silhouette]") {
  const cv::Mat bg = texturedBackground(80, 60);
  cv::Mat img = bg.clone();
  const cv::Rect person(10, 10, 20, 40), shadow(40, 30, 30, 20);
  cv::rectangle(img, person, cv::Scalar(170, 90, 40), cv::FILLED);
  img(shadow) *= 0.6;  // darker, same colour
  ForegroundOptions o;
  cv::Mat shadows;
  const cv::Mat fg = subtractBackground(img, bg, o, &shadows);
  CHECK(cv::countNonZero(fg(person)) > 0.97 * person.area());
  CHECK(cv::countNonZero(fg(shadow)) < 0.03 * shadow.area());
  CHECK(cv::countNonZero(shadows(shadow)) > 0.9 * shadow.area());
  o.suppress_shadows = false;
  CHECK(cv::countNonZero(subtractBackground(img, bg, o)(shadow)) > 0.9 * shadow.area());
  // Nothing outside the two regions differs.
  cv::Mat outside = fg.clone();
  outside(person).setTo(0);
  CHECK(cv::countNonZero(outside) == 0);
  CHECK_THROWS_WITH(subtractBackground(img, bg(cv::Rect(0, 0, 40, 30)).clone(), o),
                    Catch::Contains("one size"));
}

TEST_CASE(
    "a forearm of the wall's brightness is kept through its hand; a faint shadow and a brighter "
    "exposure beside it are not",
    "[silhouette]") {
  const cv::Scalar wall(200, 205, 210);  // BGR
  const cv::Mat bg(60, 100, CV_8UC3, wall);
  cv::Mat img = bg.clone();
  const cv::Rect hand(10, 20, 10, 10), forearm(20, 22, 30, 6), apart(70, 22, 20, 6),
      faint(10, 30, 10, 20), brighter(10, 5, 10, 15);
  cv::rectangle(img, hand, cv::Scalar(120, 150, 200), cv::FILLED);
  // Under the threshold's distance (28 of 30) but of another hue than the wall.
  cv::rectangle(img, forearm, cv::Scalar(180, 205, 230), cv::FILLED);
  cv::rectangle(img, apart, cv::Scalar(180, 205, 230), cv::FILLED);
  img(faint) *= 0.93;     // dimmed less than a shadow is, its hue kept
  img(brighter) *= 1.08;  // the exposure's drift, its hue kept
  ForegroundOptions o;
  REQUIRE(o.weak_threshold > 0);
  const cv::Mat fg = subtractBackground(img, bg, o);
  CHECK(cv::countNonZero(fg(hand)) == hand.area());
  CHECK(cv::countNonZero(fg(forearm)) == forearm.area());
  CHECK(cv::countNonZero(fg(apart)) == 0);  // touches no pixel over the threshold
  CHECK(cv::countNonZero(fg(faint)) == 0);
  CHECK(cv::countNonZero(fg(brighter)) == 0);
  o.weak_threshold = 0;
  CHECK(cv::countNonZero(subtractBackground(img, bg, o)(forearm)) == 0);
}

TEST_CASE("a grey shirt against a grey wall that differs only in texture is kept, its shadow not",
          "[silhouette]") {
  // A grey wall with vertical panels (a texture), a flat grey shirt of the wall's own colour at
  // 72% of its brightness (as a shadow would be), and a true shadow: the wall at 60%.
  const int w = 120, h = 80;
  cv::Mat bg(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int v = 160 + ((x / 4) % 2 ? 22 : -22) + (y % 7 == 0 ? -15 : 0);
      bg.at<cv::Vec3b>(y, x) = cv::Vec3b(v, v, v);
    }
  cv::Mat img = bg.clone();
  const cv::Rect shirt(10, 10, 40, 60), shadow(70, 20, 40, 50);
  img(shirt).setTo(cv::Scalar(115, 115, 115));
  img(shadow) *= 0.6;
  cv::Mat noise(h, w, CV_16SC3);
  cv::RNG(3).fill(noise, cv::RNG::NORMAL, 0, 3);
  cv::Mat noisy;
  img.convertTo(noisy, CV_16SC3);
  noisy += noise;
  noisy.convertTo(img, CV_8UC3);

  ForegroundOptions o;
  const cv::Mat fg = subtractBackground(img, bg, o);
  // The window straddling the shirt's edge sees some wall: the rim is the texture test's loss.
  CHECK(cv::countNonZero(fg(shirt)) > 0.9 * shirt.area());
  CHECK(cv::countNonZero(fg(shadow)) < 0.05 * shadow.area());
  // The colour tests alone take the shirt for a shadow.
  o.shadow_texture = false;
  CHECK(cv::countNonZero(subtractBackground(img, bg, o)(shirt)) < 0.2 * shirt.area());
}

TEST_CASE("the outline that colour alone marks is dropped, an outline of brightness kept",
          "[silhouette]") {
  // A pink wall; a blue shirt of the wall's brightness (colour alone tells it) and a dark
  // trouser leg beside it; a ring one pixel wide round the shirt of the wall's brightness with
  // some of the shirt's colour, as 4:2:0 colour bleeds.
  const int w = 90, h = 70;
  const cv::Vec3b wall(150, 110, 200), shirt(200, 150, 110), bleed(165, 120, 175);
  cv::Mat bg(h, w, CV_8UC3, cv::Scalar(wall[0], wall[1], wall[2]));
  cv::Mat img = bg.clone();
  const cv::Rect shirt_box(10, 10, 30, 50), ring(9, 9, 32, 52), leg(60, 10, 15, 50);
  img(ring).setTo(cv::Scalar(bleed[0], bleed[1], bleed[2]));
  img(shirt_box).setTo(cv::Scalar(shirt[0], shirt[1], shirt[2]));
  img(leg).setTo(cv::Scalar(40, 40, 40));
  cv::Mat mask(h, w, CV_8UC1, cv::Scalar(0));
  mask(ring).setTo(255);  // the colour test took the ring too
  mask(leg).setTo(255);
  cv::Mat refined = mask.clone();
  dropColourOnlyOutline(refined, img, bg, 10.0);
  CHECK(cv::countNonZero(refined(ring)) == shirt_box.area());  // the ring gone, the shirt kept
  CHECK(cv::countNonZero(refined(leg)) == leg.area());         // brightness marks its outline
  // Only one pixel: the shirt's own outline (colour alone too) stays once the ring is gone.
  CHECK(cv::countNonZero(refined) == cv::countNonZero(mask) - (ring.area() - shirt_box.area()));
  // Where told to skip (an undecided background), the ring stays.
  cv::Mat skip(h, w, CV_8UC1, cv::Scalar(255));
  cv::Mat kept = mask.clone();
  dropColourOnlyOutline(kept, img, bg, 10.0, skip);
  CHECK(cv::countNonZero(kept != mask) == 0);
  CHECK_THROWS_WITH(dropColourOnlyOutline(kept, img(cv::Rect(0, 0, 10, 10)), bg, 10.0),
                    Catch::Contains("one size"));
}

TEST_CASE("a few shadow-coloured pixels that happen to follow the texture confirm no shadow",
          "[silhouette]") {
  // A wall of random grey texture. A red sleeve (no shadow's colour) crossed by a 1-pixel line of
  // the wall dimmed to 60%, as a fold of a dark shirt can by chance: its window holds 7 shadow
  // pixels that correlate perfectly with the wall. A broad true shadow beside it, the wall at 60%.
  // (Doubted pixels are those the colour tests alone decide, where the wall has no texture.)
  const int w = 120, h = 80;
  cv::Mat grey(h, w, CV_8UC1);
  cv::RNG(5).fill(grey, cv::RNG::UNIFORM, 110, 210);
  cv::Mat bg;
  cv::cvtColor(grey, bg, cv::COLOR_GRAY2BGR);
  cv::Mat img = bg.clone();
  const cv::Rect sleeve(10, 10, 21, 60), line(20, 10, 1, 60), shadow(60, 10, 50, 60);
  img(sleeve).setTo(cv::Scalar(40, 40, 200));
  img(line) = bg(line) * 0.6;
  img(shadow) = bg(shadow) * 0.6;
  const cv::Rect line_inside(20, 20, 1, 40);  // away from the sleeve's ends

  ForegroundOptions o;
  cv::Mat shadows, doubted;
  cv::Mat fg = subtractBackground(img, bg, o, &shadows, &doubted);
  // The line is a shadow by colour on a textured wall, but too few pixels confirm it: the person's.
  CHECK(cv::countNonZero(fg(line_inside)) == line_inside.area());
  // The broad shadow's windows are full: it is confirmed, neither the person nor doubted inside.
  const cv::Rect shadow_inside(65, 15, 40, 50);
  CHECK(cv::countNonZero(shadows(shadow_inside)) == shadow_inside.area());
  CHECK(cv::countNonZero(fg(shadow_inside)) == 0);
  CHECK(cv::countNonZero(doubted(shadow_inside)) == 0);
  // Without the significance the line's chance correlation confirms it as shadow.
  o.shadow_min_significance = 0;
  fg = subtractBackground(img, bg, o, &shadows, &doubted);
  CHECK(cv::countNonZero(fg(line_inside)) == 0);
  CHECK(cv::countNonZero(shadows(line_inside)) == line_inside.area());
}

TEST_CASE(
    "silhouette.extract holds on a dark-skinned subject in dark clothes before a light wall, "
    "with the lamp's shadow on the floor and the wall",
    "[silhouette][synth]") {
  test::TempDir dir;
  SynthOptions o;
  o.motion = "builtin:walk";
  o.frames = 12;
  o.images = true;
  o.scene = "room:skin=1,clothes=dark";
  o.out = dir.file("room");
  generateDataset(o);
  // The frames hold a cast shadow: room pixels outside the subject darkened well below the plate.
  auto dataset = Dataset::open(o.out);
  int shadowed = 0;
  for (int c = 0; c < static_cast<int>(dataset->rig().cameras.size()); ++c) {
    std::string problem;
    const cv::Mat img = dataset->loadImage(c, 6, problem),
                  mask = dataset->loadSilhouette(c, 6, problem);
    cv::Mat grey_img, grey_bg;
    cv::cvtColor(img, grey_img, cv::COLOR_BGR2GRAY);
    cv::cvtColor(dataset->background(c), grey_bg, cv::COLOR_BGR2GRAY);
    grey_img.convertTo(grey_img, CV_32F);
    grey_bg.convertTo(grey_bg, CV_32F);
    const cv::Mat dark = (grey_img < 0.75 * grey_bg) & (mask == 0);
    shadowed += cv::countNonZero(dark);
  }
  INFO("shadowed room pixels in frame 6: " << shadowed);
  CHECK(shadowed > 2000);

  const MaskScoreSummary s = scoreExtraction(o.out, 0, o.frames, {});
  INFO("IoU mean " << s.iou_mean << ", 10th percentile " << s.iou_p10 << ", missed "
                   << s.missed_mean << ", false positive " << s.false_positive_mean);
  CHECK(s.iou_mean >= 0.97);
  CHECK(s.iou_p10 >= 0.94);
  WARN("silhouette.extract, dark subject in the room: IoU mean " << s.iou_mean << ", p10 "
                                                                 << s.iou_p10);
  // With the other cameras deciding the doubted pixels, the floor shadow stays out.
  const MaskScoreSummary views = scoreExtraction(o.out, 0, o.frames, {{"consistency", "true"}});
  INFO("with consistency: IoU mean " << views.iou_mean << ", false positive "
                                     << views.false_positive_mean);
  CHECK(views.iou_mean >= 0.97);
  CHECK(views.false_positive_mean < 0.02);
}

TEST_CASE("a background that follows drifting exposure keeps the room out of the masks",
          "[silhouette][synth]") {
  test::TempDir dir;
  SynthOptions o;
  o.motion = "builtin:walk";
  o.frames = 60;
  o.images = true;
  o.scene = "room:skin=0.5,clothes=bright,shadow=0,drift=0.15";
  o.out = dir.file("drift");
  generateDataset(o);
  // The second half's masks, with the background fixed and following the frames.
  const MaskScoreSummary fixed = scoreExtraction(o.out, 30, 60, {{"background_rate", "0"}}),
                         following = scoreExtraction(o.out, 30, 60, {{"background_rate", "0.25"}});
  INFO("fixed background: IoU " << fixed.iou_mean << ", false positives "
                                << fixed.false_positive_mean << ", cameras left out "
                                << fixed.missing << "; following: IoU " << following.iou_mean
                                << ", false positives " << following.false_positive_mean);
  CHECK(following.missing == 0);
  CHECK(following.false_positive_mean < 0.05);
  CHECK(following.iou_mean > 0.9);
  CHECK(fixed.iou_mean < following.iou_mean - 0.05);
}

TEST_CASE("clean-up drops specks and small blobs, fills small holes, keeps large ones",
          "[silhouette]") {
  cv::Mat raw(200, 200, CV_8UC1, cv::Scalar(0));
  cv::rectangle(raw, cv::Rect(50, 20, 60, 160), cv::Scalar(255), cv::FILLED);  // the person
  cv::rectangle(raw, cv::Rect(70, 60, 4, 4), cv::Scalar(0), cv::FILLED);       // a small hole
  cv::rectangle(raw, cv::Rect(60, 100, 40, 40), cv::Scalar(0),
                cv::FILLED);  // a large hole (arm gap)
  cv::rectangle(raw, cv::Rect(150, 150, 8, 8), cv::Scalar(255), cv::FILLED);  // a false blob
  raw.at<uchar>(5, 5) = 255;                                                  // a speck
  CleanupOptions o;
  o.max_hole_fraction = 0.005;
  const cv::Mat clean = cleanMask(raw, o);
  CHECK(clean.at<uchar>(5, 5) == 0);
  CHECK(cv::countNonZero(clean(cv::Rect(150, 150, 8, 8))) == 0);
  CHECK(cv::countNonZero(clean(cv::Rect(70, 60, 4, 4))) == 16);
  CHECK(cv::countNonZero(clean(cv::Rect(62, 102, 36, 36))) == 0);
  CleanupOptions two = o;
  two.max_components = 2;
  two.min_component_fraction = 0.001;
  CHECK(cv::countNonZero(cleanMask(raw, two)(cv::Rect(150, 150, 8, 8))) >
        56);  // the opening rounds its corners
  CHECK(maskIoU(clean, clean) == 1.0);
  CHECK(maskIoU(raw, cv::Mat(200, 200, CV_8UC1, cv::Scalar(0))) == 0.0);
}

TEST_CASE("the components the clean-up would drop are taken out of the mask whole",
          "[silhouette]") {
  cv::Mat mask(120, 160, CV_8UC1, cv::Scalar(0));
  cv::rectangle(mask, cv::Rect(10, 10, 40, 90), cv::Scalar(255), cv::FILLED);   // the body
  cv::rectangle(mask, cv::Rect(70, 20, 10, 10), cv::Scalar(255), cv::FILLED);   // a hand, 3%
  cv::rectangle(mask, cv::Rect(100, 60, 30, 40), cv::Scalar(255), cv::FILLED);  // a blob, 33%
  CleanupOptions o;  // one component, at least a tenth of the largest
  cv::Mat kept = mask.clone();
  const cv::Mat rest = takeSmallerComponents(kept, o);
  CHECK(cv::countNonZero(kept) == 40 * 90);
  CHECK(cv::countNonZero(rest) == 10 * 10 + 30 * 40);
  CHECK(cv::countNonZero(rest(cv::Rect(10, 10, 40, 90))) == 0);
  // Two components kept: the blob stays, and the hand, under a tenth of the body, still goes.
  o.max_components = 2;
  kept = mask.clone();
  CHECK(cv::countNonZero(takeSmallerComponents(kept, o)) == 10 * 10);
  CHECK(cv::countNonZero(kept) == 40 * 90 + 30 * 40);
  // Any number of components: the hand, under a tenth of the body, still goes.
  o.max_components = 0;
  kept = mask.clone();
  CHECK(cv::countNonZero(takeSmallerComponents(kept, o)) == 10 * 10);
  // All components kept: nothing to take.
  o.min_component_fraction = 0;
  kept = mask.clone();
  CHECK(cv::countNonZero(takeSmallerComponents(kept, o)) == 0);
  CHECK(cv::countNonZero(kept) == cv::countNonZero(mask));
}

TEST_CASE(
    "with consistency_components the other views keep the legs a gap cut off in one camera and "
    "drop a blob that only one camera sees",
    "[silhouette][synth]") {
  test::TempDir dir;
  SynthOptions o;
  o.motion = "builtin:walk";
  o.frames = 3;
  o.images = true;
  o.out = dir.file("walk");
  generateDataset(o);
  auto dataset = Dataset::open(o.out);
  const int frame = 1;
  std::string problem;
  cv::Mat image = dataset->loadImage(0, frame, problem);
  const cv::Mat truth = dataset->loadSilhouette(0, frame, problem);
  const cv::Mat plate = dataset->background(0);
  REQUIRE_FALSE(image.empty());
  // A band of the plate painted across the person at two thirds of his height (the thighs) cuts
  // his legs off in camera 0's frame; a red square far from him is a blob only camera 0 sees.
  const cv::Rect person = cv::boundingRect(truth);
  const int cut = person.y + 2 * person.height / 3;
  const cv::Rect band(0, cut, image.cols, 4);
  plate(band).copyTo(image(band));
  const cv::Rect below(0, cut + 4, image.cols, image.rows - cut - 4);
  const cv::Mat legs = truth & 0;
  truth(below).copyTo(legs(below));
  const cv::Rect blob(person.x > image.cols / 2 ? 10 : image.cols - 40, 10, 30, 30);
  image(blob).setTo(cv::Scalar(0, 0, 255));
  REQUIRE(cv::imwrite(dataset->imagePath(0, frame), image));

  auto camera0 = [&](const std::string& decide, const std::string& consistency = "true") {
    auto stage =
        extractStage(o.out, {{"consistency", consistency}, {"consistency_components", decide}});
    FrameContext f(Dataset::open(o.out)->frame(frame));
    return std::get<SilhouetteSet>(stage->process(f.frames, f)).masks[0];
  };
  const double leg_pixels = cv::countNonZero(legs);
  REQUIRE(leg_pixels > 200);
  const cv::Mat dropped = camera0("false"), decided = camera0("true");
  INFO("leg pixels " << leg_pixels);
  // The clean-up alone keeps the largest component, the torso: the legs go with the blob.
  CHECK(cv::countNonZero(dropped & legs) < 0.05 * leg_pixels);
  CHECK(cv::countNonZero(decided & legs) > 0.8 * leg_pixels);
  CHECK(cv::countNonZero(dropped(blob)) == 0);
  CHECK(cv::countNonZero(decided(blob)) < 0.05 * blob.area());
  // Without consistency there are no other views to ask: the option changes nothing.
  CHECK(cv::countNonZero(camera0("true", "false") != camera0("false", "false")) == 0);
}

TEST_CASE("clean-up fills only holes closed all round, at the image's border and its box's too",
          "[silhouette]") {
  cv::Mat raw(120, 160, CV_8UC1, cv::Scalar(0));
  cv::rectangle(raw, cv::Rect(0, 30, 70, 80), cv::Scalar(255), cv::FILLED);  // at the left border
  cv::rectangle(raw, cv::Rect(30, 60, 4, 4), cv::Scalar(0), cv::FILLED);     // closed all round
  cv::rectangle(raw, cv::Rect(40, 30, 4, 6), cv::Scalar(0), cv::FILLED);  // open at the box's top
  cv::rectangle(raw, cv::Rect(0, 80, 4, 4), cv::Scalar(0), cv::FILLED);   // open at the image's
  CleanupOptions o;
  o.open_radius_px = 0;
  o.close_radius_px = 0;
  o.max_hole_fraction = 0.01;
  const cv::Mat clean = cleanMask(raw, o);
  CHECK(cv::countNonZero(clean(cv::Rect(30, 60, 4, 4))) == 16);
  CHECK(cv::countNonZero(clean(cv::Rect(40, 30, 4, 6))) == 0);
  CHECK(cv::countNonZero(clean(cv::Rect(0, 80, 4, 4))) == 0);
  CHECK(cv::countNonZero(clean) == 70 * 80 - 24 - 16);
  // A closing of radius 3 fills the notch at the box's top below its mouth (no disk of 7 pixels
  // fits between its walls 4 apart) and grows nothing beyond the person.
  CleanupOptions closing = o;
  closing.close_radius_px = 3;
  const cv::Mat closed = cleanMask(raw, closing);
  CHECK(cv::countNonZero(closed(cv::Rect(40, 32, 4, 4))) == 16);
  CHECK(cv::countNonZero(closed(cv::Rect(70, 30, 10, 80))) == 0);
  CHECK(cv::countNonZero(cleanMask(cv::Mat(50, 50, CV_8UC1, cv::Scalar(0)), closing)) == 0);
}

TEST_CASE("the distance test calls every pixel by its colour distance, whatever the row's width",
          "[silhouette]") {
  // Widths that do and do not fill the vector registers, thresholds under and over 256 (whose
  // square no 16-bit sum holds).
  for (int width : {16, 37, 101}) {
    cv::Mat image(9, width, CV_8UC3), background(9, width, CV_8UC3);
    cv::RNG rng(width);
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    rng.fill(background, cv::RNG::UNIFORM, 0, 256);
    for (double threshold : {30.0, 200.0, 300.0}) {
      ForegroundOptions o;
      o.threshold = threshold;
      o.weak_threshold = 0;
      o.suppress_shadows = false;
      const cv::Mat fg = subtractBackground(image, background, o);
      int wrong = 0;
      for (int y = 0; y < image.rows; ++y)
        for (int x = 0; x < width; ++x) {
          const cv::Vec3b a = image.at<cv::Vec3b>(y, x), b = background.at<cv::Vec3b>(y, x);
          double d2 = 0;
          for (int k = 0; k < 3; ++k) d2 += (a[k] - b[k]) * (a[k] - b[k]);
          wrong += (fg.at<uchar>(y, x) != 0) != (d2 > threshold * threshold);
        }
      INFO("width " << width << ", threshold " << threshold);
      CHECK(wrong == 0);
    }
  }
}

TEST_CASE("closing first keeps a torso the tests left in fragments; specks still go",
          "[silhouette]") {
  cv::Mat raw(120, 120, CV_8UC1, cv::Scalar(0));
  cv::rectangle(raw, cv::Rect(40, 10, 20, 20), cv::Scalar(255), cv::FILLED);  // the head
  // The torso as a checkerboard of pixels: no pixel has a neighbour above, below or beside it.
  for (int y = 30; y < 90; ++y)
    for (int x = 35; x < 65; ++x)
      if ((x + y) % 2 == 0) raw.at<uchar>(y, x) = 255;
  raw.at<uchar>(100, 100) = 255;  // a speck
  CleanupOptions o;
  o.max_components = 0;
  const cv::Rect torso(36, 32, 28, 56);
  const cv::Mat opened_first = cleanMask(raw, o);
  CHECK(cv::countNonZero(opened_first(torso)) == 0);  // the opening erases the lattice
  o.close_first = true;
  const cv::Mat closed_first = cleanMask(raw, o);
  CHECK(cv::countNonZero(closed_first(torso)) > 0.95 * torso.area());
  CHECK(closed_first.at<uchar>(100, 100) == 0);
  CHECK(cv::countNonZero(closed_first(cv::Rect(40, 10, 20, 20))) >= 396);  // corners rounded
}

TEST_CASE("silhouette.extract recovers the rendered masks from synthetic colour frames",
          "[silhouette][synth]") {
  test::TempDir dir;
  SynthOptions o;
  o.frames = 30;
  o.images = true;
  o.out = dir.file("clean");
  generateDataset(o);
  o.noise = "noisy";
  o.out = dir.file("noisy");
  generateDataset(o);  // same motion and seed: the same rendered bodies, noisy frames and masks

  SECTION("static model on background.png, clean frames") {
    const IoUFigures fig = extractAndCompare(dir.file("clean"), dir.file("clean"), 30, {});
    INFO("clean frames: mean IoU " << fig.mean << ", worst " << fig.min << " over "
                                   << fig.camera_frames);
    CHECK(fig.mean > 0.95);
    CHECK(fig.min > 0.9);
    WARN("silhouette.extract, clean synthetic frames: mean IoU " << fig.mean << ", worst "
                                                                 << fig.min);
  }
  SECTION(
      "static model on noisy frames (sensor noise, flicker, cast shadow), against the clean "
      "masks") {
    const IoUFigures fig = extractAndCompare(dir.file("noisy"), dir.file("clean"), 30, {});
    CHECK(fig.mean > 0.92);
    WARN("silhouette.extract, noisy synthetic frames: mean IoU " << fig.mean << ", worst "
                                                                 << fig.min);
    // Without the chromaticity test, the cast shadow becomes part of the person.
    const IoUFigures no_shadow =
        extractAndCompare(dir.file("noisy"), dir.file("clean"), 30, {{"shadows", "false"}});
    CHECK(no_shadow.mean < fig.mean - 0.02);
  }
  SECTION("MOG2 and KNN, started from background.png") {
    for (const char* method : {"mog2", "knn"}) {
      const IoUFigures fig =
          extractAndCompare(dir.file("clean"), dir.file("clean"), 30, {{"method", method}});
      CHECK(fig.mean > 0.85);
      WARN("silhouette.extract method " << method << ": mean IoU " << fig.mean);
    }
  }
}

TEST_CASE("without background.png, the median of frames spread over the sequence serves",
          "[silhouette][synth]") {
  test::TempDir dir;
  SynthOptions o;
  o.motion = "builtin:walk";
  o.frames = 150;  // the subject walks on: no pixel is covered in half of 25 frames 6 apart
  o.images = true;
  o.rig = "tri3";
  o.out = dir.file("ds");
  generateDataset(o);
  for (const char* cam : {"C1", "C2", "C3"})
    fs::remove(dir.file(std::string("ds/") + cam + "/background.png"));
  const IoUFigures fig = extractAndCompare(dir.file("ds"), dir.file("ds"), 150,
                                           {{"background", "median"}, {"median_stride", "6"}});
  CHECK(fig.mean > 0.95);
  // Closing first is for masks against a plate: against the median it is left out.
  const IoUFigures closing_first = extractAndCompare(
      dir.file("ds"), dir.file("ds"), 150,
      {{"background", "median"}, {"median_stride", "6"}, {"close_first", "true"}});
  CHECK(closing_first.mean == fig.mean);
  WARN("silhouette.extract, median background of 25 frames: mean IoU " << fig.mean << ", worst "
                                                                       << fig.min);
  // The estimate from the capture (what auto takes with the rig's volume) serves as well here.
  const IoUFigures estimated = extractAndCompare(dir.file("ds"), dir.file("ds"), 150, {});
  CHECK(estimated.mean > 0.95);
  CHECK_THROWS_WITH(extractAndCompare(dir.file("ds"), dir.file("ds"), 1, {{"background", "file"}}),
                    Catch::Contains("background.png: not found"));
}

TEST_CASE("silhouette.extract leaves out a camera without a colour frame and names bad options",
          "[silhouette]") {
  test::TempDir dir;
  SynthOptions o;
  o.frames = 3;
  o.images = true;
  o.rig = "tri3";
  o.out = dir.file("ds");
  generateDataset(o);
  fs::remove(dir.file("ds/C2/image/000001.png"));
  auto stage = builtinStages().create("silhouette.extract");
  auto dataset = Dataset::open(dir.file("ds"));
  StageContext ctx;
  ctx.rig = dataset->rig();
  ctx.dataset_dir = dir.file("ds");
  stage->initialize(ctx);
  FrameContext frame(dataset->frame(1));
  const Payload out = stage->process(frame.frames, frame);
  const auto& set = std::get<SilhouetteSet>(out);
  CHECK(set.masks[1].empty());
  CHECK(set.available() == 2);
  stage->options().set("method", "gmm");
  CHECK_THROWS_WITH(stage->initialize(ctx), Catch::Contains("static, mog2, knn"));
  stage->options().set("method", "static");
  stage->options().set("shadow_min_brightness", "0.95");
  CHECK_THROWS_WITH(stage->initialize(ctx), Catch::Contains("shadow_min_brightness"));
  stage->options().set("shadow_min_brightness", "0.35");
  stage->options().set("consistency_step", "0");
  CHECK_THROWS_WITH(stage->initialize(ctx), Catch::Contains("consistency_step"));
  stage->options().set("consistency_step", "0.03");
  stage->options().set("consistency", "true");
  StageContext no_volume = ctx;
  no_volume.rig.volume.reset();
  CHECK_THROWS_WITH(stage->initialize(no_volume), Catch::Contains("volume"));
  stage->options().set("consistency", "false");
  stage->options().set("background", "estimate");
  CHECK_THROWS_WITH(stage->initialize(no_volume),
                    Catch::Contains("estimate needs the rig's capture volume"));
  stage->options().set("background", "guess");
  CHECK_THROWS_WITH(stage->initialize(ctx),
                    Catch::Contains("must be auto, file, estimate or median, not 'guess'"));
  stage->options().set("background", "auto");
  stage->options().set("estimate_cell", "-1");
  CHECK_THROWS_WITH(stage->initialize(ctx), Catch::Contains("estimate_cell"));
  stage->options().set("estimate_cell", "0.04");
  // A threshold under the weak one's default names the weak one, and how to turn it off.
  stage->options().set("threshold", "8");
  CHECK_THROWS_WITH(stage->initialize(ctx), Catch::Contains("weak_threshold") &&
                                                Catch::Contains("threshold is 8") &&
                                                Catch::Contains("0 turns it off"));
  stage->options().set("threshold", "30");
  CHECK_THROWS_WITH(stage->options().set("treshold", "3"), Catch::Contains("threshold"));
}

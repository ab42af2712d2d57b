#include "voxcap/silhouette/extract_stage.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "voxcap/core/error.h"
#include "voxcap/core/parallel.h"
#include "voxcap/core/voxel_grid.h"
#include "voxcap/io/dataset.h"
#include "voxcap/silhouette/background_estimate.h"
#include "voxcap/silhouette/colour_decision.h"
#include "voxcap/silhouette/view_consistency.h"

namespace fs = std::filesystem;

namespace voxcap {

void SilhouetteExtractStage::declareOptions(Options& o) {
  o.add("method", "background model: static (background image), mog2 or knn (OpenCV, adaptive)",
        &method_, "static");
  o.add("background",
        "where the background comes from: auto (background.png, else estimate when the rig has a "
        "volume, else median), file (background.png only), estimate (from the frames the "
        "cameras' hull leaves uncovered) or median (of frames)",
        &background_, "auto");
  o.add("median_frames", "frames in a median background", &median_frames_, 25);
  o.add("median_stride", "frames between two frames of a median background", &median_stride_, 10);
  o.add("estimate_frames", "estimate: frames spread over the sequence to build it from",
        &estimate_frames_, 25);
  o.add("estimate_cell", "estimate: metres, the cells of the coarse hull that covers the subject",
        &estimate_cell_, 0.04);
  o.add("undecided_colour",
        "estimate: the pixels no frame showed uncovered are decided in each frame by its colours "
        "(GrabCut: the subject's from its certain pixels, the background's from around them); "
        "false: by the other cameras, or the subject's without consistency",
        &undecided_colour_, true);
  o.add("threshold", "colour distance (0..441) above which a pixel is foreground (static)",
        &threshold_, 30.0);
  o.add("weak_threshold",
        "colour distance above which a pixel of another chromaticity than the background's is "
        "foreground too when it touches, through such pixels, one over threshold (hysteresis; "
        "0: off)",
        &weak_threshold_, 10.0);
  o.add("shadows", "suppress cast shadows (chromaticity test)", &shadows_, true);
  o.add("shadow_min_brightness",
        "a shadow keeps at least this fraction of the background's brightness", &shadow_min_, 0.35);
  o.add("shadow_max_brightness", "...and at most this fraction", &shadow_max_, 0.92);
  o.add("shadow_max_chroma",
        "a shadow's normalised rgb differs from the background's by under this", &shadow_chroma_,
        0.035);
  o.add("shadow_texture",
        "a shadow must also keep the background's texture (normalised cross-correlation over a "
        "window)",
        &shadow_texture_, true);
  o.add("shadow_window_px", "the texture test's window radius, pixels", &shadow_window_, 3);
  o.add("shadow_min_ncc", "a shadow's correlation with the background over the window, at least",
        &shadow_ncc_, 0.5);
  o.add("shadow_min_significance",
        "...and at least this many standard errors of a chance correlation (1 / sqrt(n - 1) over "
        "n pixels), so that a few pixels cannot confirm a shadow; 0: off",
        &shadow_significance_, 3.0);
  o.add("chroma_half_resolution",
        "the frames' colour is known at half the resolution of their brightness (JPEG, video: "
        "4:2:0) and bleeds a pixel across the outline: an outline pixel that differs from the "
        "background by colour alone is not the person's",
        &chroma_half_, false);
  o.add("shadow_min_contrast",
        "the background's grey standard deviation over the window below which it has no texture "
        "to compare (the colour tests decide there)",
        &shadow_contrast_, 5.0);
  o.add("consistency",
        "let the other cameras decide the shadows that no texture confirms: such a pixel is the "
        "person where its ray meets a point every other camera sees as the person or doubts, one "
        "of them for certain (needs the rig's volume)",
        &consistency_, false);
  o.add("consistency_step", "metres between the points tried along a doubted pixel's ray",
        &consistency_step_, 0.03);
  o.add("consistency_floor",
        "metres above the floor below which no point is tried (a cast shadow lies on the floor, "
        "by the feet the other views see)",
        &consistency_floor_, 0.1);
  o.add("consistency_floor_shadows",
        "a shadow lies on a surface: a doubted pixel whose ray meets the floor where every other "
        "camera that sees the spot calls it shadow stays a shadow",
        &consistency_floor_shadows_, false);
  o.add("consistency_components",
        "with consistency (ignored without), on the cameras with background.png: the parts of a "
        "mask beyond max_components (a hand the clean-up cut off, a blob elsewhere) are doubted "
        "instead of dropped, kept where the other cameras see the subject along their rays "
        "(against a background estimated from the frames, the estimate's ghosts confirm each "
        "other: they are the subject of other instants)",
        &consistency_components_, false);
  o.add("open_px", "radius of the morphological opening (specks), pixels; 0: none", &open_px_, 1);
  o.add("close_px", "radius of the morphological closing (cracks), pixels; 0: none", &close_px_, 1);
  o.add("close_first",
        "close before opening, on the cameras with background.png: fragments a pixel apart (a "
        "shirt the tests half took for the wall) join and survive the opening, which still "
        "removes isolated specks (against a background estimated from the frames it joins the "
        "estimate's errors to the person)",
        &close_first_, false);
  o.add("max_components", "keep at most this many connected components (0: all)", &max_components_,
        1);
  o.add("min_component_fraction",
        "a kept component has at least this fraction of the largest's area",
        &min_component_fraction_, 0.1);
  o.add("max_hole_fraction", "fill holes under this fraction of the silhouette's area (0: none)",
        &max_hole_fraction_, 0.001);
  o.add("history", "frames of history of the mog2 / knn models", &history_, 300);
  o.add("background_rate",
        "static model: each frame's background pixels move the background this fraction of the "
        "way to the frame, for light that drifts (0: fixed)",
        &background_rate_, 0.0);
  cameras_.declareOptions(o);
}

void SilhouetteExtractStage::checkOptions() const {
  try {
    parseExtractMethod(method_);
  } catch (const Error& e) {
    throw optionError("method", e.what());
  }
  if (background_ != "auto" && background_ != "file" && background_ != "median" &&
      background_ != "estimate")
    throw optionError("background",
                      "must be auto, file, estimate or median, not '" + background_ + "'");
  if (estimate_frames_ < 1) throw optionError("estimate_frames", "must be at least 1");
  if (!(estimate_cell_ > 0)) throw optionError("estimate_cell", "must be positive");
  if (median_frames_ < 1) throw optionError("median_frames", "must be at least 1");
  if (median_stride_ < 1) throw optionError("median_stride", "must be at least 1");
  if (!(threshold_ > 0 && threshold_ < 442)) throw optionError("threshold", "must be in (0, 442)");
  if (!(weak_threshold_ >= 0 && weak_threshold_ < threshold_))
    throw optionError("weak_threshold", fmt::format("must be in [0, threshold) (threshold is "
                                                    "{:g}; 0 turns it off)",
                                                    threshold_));
  if (!(shadow_min_ >= 0 && shadow_min_ < shadow_max_ && shadow_max_ <= 1))
    throw optionError("shadow_min_brightness",
                      "needs 0 <= shadow_min_brightness < shadow_max_brightness <= 1");
  requireNonNegative("shadow_max_chroma", shadow_chroma_);
  if (shadow_window_ < 1) throw optionError("shadow_window_px", "must be at least 1");
  if (!(shadow_ncc_ >= -1 && shadow_ncc_ <= 1))
    throw optionError("shadow_min_ncc", "must be in [-1, 1]");
  requireNonNegative("shadow_min_significance", shadow_significance_);
  requireNonNegative("shadow_min_contrast", shadow_contrast_);
  if (open_px_ < 0 || close_px_ < 0)
    throw optionError(open_px_ < 0 ? "open_px" : "close_px", "must not be negative");
  if (max_components_ < 0) throw optionError("max_components", "must not be negative");
  if (!(min_component_fraction_ >= 0 && min_component_fraction_ <= 1))
    throw optionError("min_component_fraction", "must be in [0, 1]");
  if (!(max_hole_fraction_ >= 0 && max_hole_fraction_ <= 1))
    throw optionError("max_hole_fraction", "must be in [0, 1]");
  if (history_ < 1) throw optionError("history", "must be at least 1");
  if (!(background_rate_ >= 0 && background_rate_ < 1))
    throw optionError("background_rate", "must be in [0, 1)");
  if (!(consistency_step_ > 0)) throw optionError("consistency_step", "must be positive");
  if (const auto p = cameras_.problem()) throw optionError(p->first, p->second);
}

ExtractorOptions SilhouetteExtractStage::extractorOptions() const {
  ExtractorOptions e;
  e.method = parseExtractMethod(method_);
  e.foreground.threshold = threshold_;
  e.foreground.weak_threshold = weak_threshold_;
  e.foreground.suppress_shadows = shadows_;
  e.foreground.shadow_min_brightness = shadow_min_;
  e.foreground.shadow_max_brightness = shadow_max_;
  e.foreground.shadow_max_chroma = shadow_chroma_;
  e.foreground.shadow_texture = shadow_texture_;
  e.foreground.shadow_window_px = shadow_window_;
  e.foreground.shadow_min_ncc = shadow_ncc_;
  e.foreground.shadow_min_significance = shadow_significance_;
  e.chroma_half_resolution = chroma_half_;
  e.foreground.shadow_min_contrast = shadow_contrast_;
  e.cleanup.open_radius_px = open_px_;
  e.cleanup.close_radius_px = close_px_;
  e.cleanup.close_first = close_first_;
  e.cleanup.max_components = max_components_;
  e.cleanup.min_component_fraction = min_component_fraction_;
  e.cleanup.max_hole_fraction = max_hole_fraction_;
  e.history = history_;
  e.background_rate = background_rate_;
  return e;
}

bool SilhouetteExtractStage::estimatesBackground(const StageContext& context) const {
  if (background_ == "estimate") return true;
  if (background_ != "auto" || parseExtractMethod(method_) != ExtractMethod::Static ||
      !context.rig.volume || !context.rig.volume->valid())
    return false;
  for (const Camera& cam : context.rig.cameras)
    if (!fs::exists(fs::path(context.dataset_dir) / cam.name / "background.png")) return true;
  return false;
}

void SilhouetteExtractStage::checkContext(const StageContext& context) const {
  // The estimate's coarse hull, when the estimate will run.
  if (!estimatesBackground(context) || !context.rig.volume) return;
  GridLimit limit;
  limit.max_cells = kMaxHullCells;
  try {
    requireGridFits(*context.rig.volume, estimate_cell_, limit, "estimate_cell");
  } catch (const Error& e) {
    throw Error("stage 'silhouette.extract': the background estimate's hull: " +
                std::string(e.what()));
  }
}

void SilhouetteExtractStage::prepareBackgrounds(const StageContext& context,
                                                std::vector<cv::Mat>& backgrounds,
                                                std::vector<bool>& plates) {
  const std::shared_ptr<Dataset> dataset = Dataset::open(context.dataset_dir);
  const int n = static_cast<int>(context.rig.cameras.size());
  const bool is_static = parseExtractMethod(method_) == ExtractMethod::Static;
  const bool has_volume = context.rig.volume && context.rig.volume->valid();
  backgrounds.assign(n, cv::Mat());
  undecided_.assign(n, cv::Mat());
  plates.assign(n, false);
  std::vector<int> missing;
  for (int c = 0; c < n; ++c) {
    if (background_ == "auto" || background_ == "file") backgrounds[c] = dataset->background(c);
    plates[c] = !backgrounds[c].empty();
    if (!plates[c]) missing.push_back(c);
  }
  if (missing.empty()) return;
  const std::string& first = context.rig.cameras[missing[0]].name;
  if (background_ == "file")
    throw fileError((fs::path(context.dataset_dir) / first / "background.png").string(),
                    "not found (silhouette.extract has background: file; use auto, estimate or "
                    "median to build one from the frames)");
  if (!is_static && background_ == "auto") return;  // MOG2 / KNN learn it from the frames
  auto noFrames = [&](int c) {
    return Error("silhouette.extract: camera " + context.rig.cameras[c].name +
                 " has no background.png and no colour frames in " +
                 (fs::path(context.dataset_dir) / context.rig.cameras[c].name / "image").string() +
                 " to build one from");
  };
  if (background_ == "estimate" && !has_volume)
    throw optionError("background", "estimate needs the rig's capture volume (rig.yaml: volume)");
  if (estimatesBackground(context)) {
    // Every camera's frames at the same instants, spread over the whole sequence.
    const int frames = dataset->frameCount();
    const int count = std::min(estimate_frames_, frames);
    std::vector<std::vector<cv::Mat>> samples(n, std::vector<cv::Mat>(count));
    for (int k = 0; k < count; ++k) {
      const int f = count > 1 ? static_cast<int>(std::lround(k * (frames - 1.0) / (count - 1))) : 0;
      for (int c = 0; c < n; ++c) {
        std::string problem;
        samples[c][k] = dataset->loadImage(c, f, problem);
      }
    }
    for (int c : missing) {
      bool any = false;
      for (const cv::Mat& m : samples[c]) any = any || !m.empty();
      if (!any) throw noFrames(c);
    }
    // Cameras with a plate keep it, and their frames still help the others' covers.
    ExtractorOptions for_estimate = extractorOptions();
    for_estimate.cleanup.close_first = false;  // against no plate (close_first's help)
    const std::vector<EstimatedBackground> estimated = estimateBackgrounds(
        context.rig, *context.rig.volume, samples, for_estimate, estimate_cell_);
    for (int c : missing) {
      backgrounds[c] = estimated[c].image;
      undecided_[c] = estimated[c].undecided;
      spdlog::info(
          "silhouette.extract: camera {}: background estimated from {} frames; {:.1f}% of pixels "
          "undecided (no frame shows them uncovered: {})",
          context.rig.cameras[c].name, count, 100.0 * estimated[c].undecided_fraction,
          undecided_colour_ ? "each frame's colours decide them"
          : consistency_    ? "the other cameras decide them"
                            : "counted as the subject's");
    }
    return;
  }
  for (int c : missing) {
    std::vector<cv::Mat> frames;
    for (int f : medianFrameIndices(dataset->frameCount(), median_frames_, median_stride_)) {
      std::string problem;
      cv::Mat img = dataset->loadImage(c, f, problem);
      if (!img.empty()) frames.push_back(img);
    }
    if (frames.empty()) throw noFrames(c);
    backgrounds[c] = medianBackground(frames);
    spdlog::info("silhouette.extract: camera {}: background is the median of {} frames",
                 context.rig.cameras[c].name, frames.size());
  }
}

void SilhouetteExtractStage::prepare(const StageContext& context) {
  const ExtractorOptions options = extractorOptions();
  std::vector<cv::Mat> backgrounds;
  std::vector<bool> plates;
  prepareBackgrounds(context, backgrounds, plates);
  extractors_.clear();
  names_.clear();
  decide_components_.assign(context.rig.cameras.size(), false);
  for (int c = 0; c < static_cast<int>(context.rig.cameras.size()); ++c) {
    const std::string& name = context.rig.cameras[c].name;
    names_.push_back(name);
    if (!dumpDir().empty() && !backgrounds[c].empty()) {
      fs::create_directories(dumpDir());
      cv::imwrite((fs::path(dumpDir()) / (name + "_background.png")).string(), backgrounds[c]);
      if (!undecided_[c].empty())
        cv::imwrite((fs::path(dumpDir()) / (name + "_undecided.png")).string(), undecided_[c]);
    }
    // Closing first only against a plate (close_first's help).
    ExtractorOptions own = options;
    own.cleanup.close_first = options.cleanup.close_first && plates[c];
    decide_components_[c] = consistency_ && consistency_components_ && plates[c];
    extractors_.emplace_back(own, backgrounds[c]);
  }
  cameras_.prepare(context.rig, "silhouette.extract");
  rig_ = context.rig;
  if (consistency_) {
    if (!context.rig.volume || !context.rig.volume->valid())
      throw optionError("consistency", "needs the rig's capture volume (rig.yaml: volume)");
    volume_ = *context.rig.volume;
  }
}

void SilhouetteExtractStage::prefetchInput(const FrameSet& frames) const {
  for (int c = 0; c < frames.cameraCount(); ++c) frames.image(c);
}

ViewConsistencyOptions SilhouetteExtractStage::consistencyOptions() const {
  ViewConsistencyOptions o;
  o.step = consistency_step_;
  o.floor_clearance = consistency_floor_;
  o.floor_shadows = consistency_floor_shadows_;
  return o;
}

Payload SilhouetteExtractStage::run(const Payload& input, FrameContext&) {
  const FrameSet& frames = std::get<FrameSet>(input);
  SilhouetteSet out;
  out.frame = frames.frame();
  out.masks.resize(frames.cameraCount());
  // Each camera on its own thread when the run has several: each reads its own frame slot and
  // writes its own mask. With consistency the cameras decide the doubts together before each mask
  // is cleaned.
  std::vector<cv::Mat> doubts(frames.cameraCount()), shadows(frames.cameraCount());
  parallelFor(frames.cameraCount(), [&](int c) {
    const cv::Mat& img = frames.image(c);
    if (img.empty()) return;
    out.masks[c] = extractors_[c].extractRaw(img, consistency_ ? &doubts[c] : nullptr,
                                             consistency_floor_shadows_ ? &shadows[c] : nullptr);
    // Where the background estimate is undecided, its colour is no evidence either way (it may
    // be the subject's): the frame's own colours decide (colour_decision.h), or the other views,
    // or, without either, the pixel is the subject's.
    if (undecided_[c].empty()) return;
    if (consistency_ && !doubts[c].empty()) doubts[c].setTo(0, undecided_[c]);
    if (undecided_colour_) {
      out.masks[c].setTo(0, undecided_[c]);
      out.masks[c] |= decideByColour(img, out.masks[c], undecided_[c]);
      return;
    }
    out.masks[c].setTo(consistency_ ? 0 : 255, undecided_[c]);
  });
  if (consistency_) {
    resolveDoubts(rig_, volume_, out.masks, doubts, consistencyOptions(),
                  undecided_colour_ ? std::vector<cv::Mat>() : undecided_, shadows);
  }
  parallelFor(frames.cameraCount(), [&](int c) {
    if (out.masks[c].empty()) return;
    CleanupOptions cleanup = extractors_[c].options().cleanup;
    if (decide_components_[c]) cleanup.max_components = 0, cleanup.min_component_fraction = 0;
    out.masks[c] = cleanMask(out.masks[c], cleanup);
  });
  // The components the clean-up would drop, decided by the other views: each camera's largest
  // components are certain, the rest doubted.
  std::vector<cv::Mat> smaller(frames.cameraCount());
  bool any = false;
  for (int c = 0; c < frames.cameraCount(); ++c)
    if (decide_components_[c] && !out.masks[c].empty()) {
      smaller[c] = takeSmallerComponents(out.masks[c], extractors_[c].options().cleanup);
      any = any || cv::countNonZero(smaller[c]) > 0;
    }
  if (any) resolveDoubts(rig_, volume_, out.masks, smaller, consistencyOptions(), {}, shadows);
  // Last, the outline that colour alone marks (its background unknown where undecided).
  parallelFor(frames.cameraCount(), [&](int c) {
    if (!out.masks[c].empty())
      extractors_[c].refineOutline(out.masks[c], frames.image(c), undecided_[c]);
  });
  for (int c = 0; c < frames.cameraCount(); ++c)
    if (frames.image(c).empty())
      spdlog::warn("silhouette.extract: frame {}: camera {}: {}", frames.frame(), names_[c],
                   frames.problem(c).empty() ? "no colour frame" : frames.problem(c));
  cameras_.apply(out);
  return out;
}

}  // namespace voxcap

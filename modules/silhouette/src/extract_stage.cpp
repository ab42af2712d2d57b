#include "voxcap/silhouette/extract_stage.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "voxcap/core/error.h"
#include "voxcap/core/parallel.h"
#include "voxcap/io/dataset.h"
#include "voxcap/silhouette/view_consistency.h"

namespace fs = std::filesystem;

namespace voxcap {

void SilhouetteExtractStage::declareOptions(Options& o) {
  o.add("method", "background model: static (background image), mog2 or knn (OpenCV, adaptive)",
        &method_, "static");
  o.add("background",
        "where the background comes from: auto (background.png, else a median of frames), file "
        "(background.png "
        "only) or median",
        &background_, "auto");
  o.add("median_frames", "frames in a median background", &median_frames_, 25);
  o.add("median_stride", "frames between two frames of a median background", &median_stride_, 10);
  o.add("threshold", "colour distance (0..441) above which a pixel is foreground (static)",
        &threshold_, 30.0);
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
  o.add("open_px", "radius of the morphological opening (specks), pixels; 0: none", &open_px_, 1);
  o.add("close_px", "radius of the morphological closing (cracks), pixels; 0: none", &close_px_, 1);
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
  if (background_ != "auto" && background_ != "file" && background_ != "median")
    throw optionError("background", "must be auto, file or median, not '" + background_ + "'");
  if (median_frames_ < 1) throw optionError("median_frames", "must be at least 1");
  if (median_stride_ < 1) throw optionError("median_stride", "must be at least 1");
  if (!(threshold_ > 0 && threshold_ < 442)) throw optionError("threshold", "must be in (0, 442)");
  if (!(shadow_min_ >= 0 && shadow_min_ < shadow_max_ && shadow_max_ <= 1))
    throw optionError("shadow_min_brightness",
                      "needs 0 <= shadow_min_brightness < shadow_max_brightness <= 1");
  requireNonNegative("shadow_max_chroma", shadow_chroma_);
  if (shadow_window_ < 1) throw optionError("shadow_window_px", "must be at least 1");
  if (!(shadow_ncc_ >= -1 && shadow_ncc_ <= 1))
    throw optionError("shadow_min_ncc", "must be in [-1, 1]");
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
  e.foreground.suppress_shadows = shadows_;
  e.foreground.shadow_min_brightness = shadow_min_;
  e.foreground.shadow_max_brightness = shadow_max_;
  e.foreground.shadow_max_chroma = shadow_chroma_;
  e.foreground.shadow_texture = shadow_texture_;
  e.foreground.shadow_window_px = shadow_window_;
  e.foreground.shadow_min_ncc = shadow_ncc_;
  e.foreground.shadow_min_contrast = shadow_contrast_;
  e.cleanup.open_radius_px = open_px_;
  e.cleanup.close_radius_px = close_px_;
  e.cleanup.max_components = max_components_;
  e.cleanup.min_component_fraction = min_component_fraction_;
  e.cleanup.max_hole_fraction = max_hole_fraction_;
  e.history = history_;
  e.background_rate = background_rate_;
  return e;
}

void SilhouetteExtractStage::prepare(const StageContext& context) {
  const std::shared_ptr<Dataset> dataset = Dataset::open(context.dataset_dir);
  const ExtractorOptions options = extractorOptions();
  extractors_.clear();
  names_.clear();
  for (int c = 0; c < static_cast<int>(context.rig.cameras.size()); ++c) {
    const std::string& name = context.rig.cameras[c].name;
    names_.push_back(name);
    cv::Mat background = background_ == "median" ? cv::Mat() : dataset->background(c);
    if (background.empty() && background_ == "file")
      throw fileError((fs::path(context.dataset_dir) / name / "background.png").string(),
                      "not found (silhouette.extract has background: file; use auto or median to "
                      "build one from the frames)");
    if (background.empty() &&
        (options.method == ExtractMethod::Static || background_ == "median")) {
      std::vector<cv::Mat> frames;
      for (int f : medianFrameIndices(dataset->frameCount(), median_frames_, median_stride_)) {
        std::string problem;
        cv::Mat img = dataset->loadImage(c, f, problem);
        if (!img.empty()) frames.push_back(img);
      }
      if (frames.empty())
        throw Error("silhouette.extract: camera " + name +
                    " has no background.png and no colour frames in " +
                    (fs::path(context.dataset_dir) / name / "image").string() +
                    " to build one from");
      background = medianBackground(frames);
      spdlog::info("silhouette.extract: camera {}: background is the median of {} frames", name,
                   frames.size());
    }
    if (!dumpDir().empty() && !background.empty()) {
      fs::create_directories(dumpDir());
      cv::imwrite((fs::path(dumpDir()) / (name + "_background.png")).string(), background);
    }
    extractors_.emplace_back(options, background);
  }
  cameras_.prepare(context.rig, "silhouette.extract");
  rig_ = context.rig;
  if (consistency_) {
    if (!context.rig.volume || !context.rig.volume->valid())
      throw optionError("consistency", "needs the rig's capture volume (rig.yaml: volume)");
    volume_ = *context.rig.volume;
  }
}

Payload SilhouetteExtractStage::run(const Payload& input, FrameContext&) {
  const FrameSet& frames = std::get<FrameSet>(input);
  SilhouetteSet out;
  out.frame = frames.frame();
  out.masks.resize(frames.cameraCount());
  // Each camera on its own thread when the run has several: each reads its own frame slot and
  // writes its own mask. With consistency the cameras decide the doubts together before each mask
  // is cleaned.
  std::vector<cv::Mat> doubts(frames.cameraCount());
  parallelFor(frames.cameraCount(), [&](int c) {
    const cv::Mat& img = frames.image(c);
    if (!img.empty())
      out.masks[c] = extractors_[c].extractRaw(img, consistency_ ? &doubts[c] : nullptr);
  });
  if (consistency_) {
    ViewConsistencyOptions o;
    o.step = consistency_step_;
    o.floor_clearance = consistency_floor_;
    resolveDoubts(rig_, volume_, out.masks, doubts, o);
  }
  parallelFor(frames.cameraCount(), [&](int c) {
    if (!out.masks[c].empty())
      out.masks[c] = cleanMask(out.masks[c], extractors_[c].options().cleanup);
  });
  for (int c = 0; c < frames.cameraCount(); ++c)
    if (frames.image(c).empty())
      spdlog::warn("silhouette.extract: frame {}: camera {}: {}", frames.frame(), names_[c],
                   frames.problem(c).empty() ? "no colour frame" : frames.problem(c));
  cameras_.apply(out);
  return out;
}

}  // namespace voxcap

#include "voxcap/importers/recording_import.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/io/dataset.h"
#include "voxcap/io/frame_source.h"
#include "voxcap/io/rig_io.h"
#include "voxcap/silhouette/background.h"

namespace fs = std::filesystem;

namespace voxcap {
namespace {

// Video codecs code frames in blocks of 16 pixels and crop the decoded frame to its display size;
// a calibration made on the coded size then reads a frame up to a block wider or taller than the
// video. Pixel coordinates from the top-left corner are the same in both.
constexpr int kCodecBlockPx = 16;

// The median of `count` frames `stride` apart among the `available` from `first` on
// (medianFrameIndices, as silhouette.extract picks them).
cv::Mat medianOf(FrameSource& source, int first, int available, int count, int stride) {
  std::vector<cv::Mat> frames;
  for (int f : medianFrameIndices(available, count, std::max(1, stride))) {
    std::string problem;
    cv::Mat m = source.read(first + f, problem);
    if (!m.empty()) frames.push_back(m);
  }
  if (frames.empty()) throw fileError(source.path(), "no readable frames for a median background");
  return medianBackground(frames);
}

}  // namespace

std::pair<std::string, std::string> splitAssignment(const std::string& text,
                                                    const std::string& what) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw Error(what + " '" + text + "': expected CAMERA=VALUE");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

ImportSummary importRecording(const RecordingImport& imp,
                              const std::function<void(int, int)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (imp.out.empty()) throw Error("no output folder given (--out DIR)");
  if (imp.recordings.empty()) throw Error("no camera recordings to import");
  if (imp.image_format != "png" && imp.image_format != "jpg")
    throw Error("image format '" + imp.image_format + "' (valid: png, jpg)");

  Rig rig = imp.rig;
  rig.cameras.clear();
  std::vector<std::unique_ptr<FrameSource>> sources;
  for (const CameraRecording& r : imp.recordings) {
    const int c = imp.rig.cameraIndex(r.camera);
    if (c < 0) {
      std::string names;
      for (const Camera& cam : imp.rig.cameras) names += (names.empty() ? "" : ", ") + cam.name;
      throw Error("camera '" + r.camera + "' is not in the rig (cameras: " + names + ")");
    }
    sources.push_back(FrameSource::open(r.source, r.offset));
    const cv::Size size = sources.back()->frameSize();
    Camera cam = imp.rig.cameras[c];
    const int short_x = cam.width - size.width, short_y = cam.height - size.height;
    const bool cropped = short_x >= 0 && short_y >= 0 && short_x < kCodecBlockPx &&
                         short_y < kCodecBlockPx && (short_x > 0 || short_y > 0);
    if (cropped) {
      spdlog::warn(
          "import: {}: frames are {}x{}, the rig says {}x{} for camera {}: taken as the coded "
          "frame cropped at its right and bottom (same pixel coordinates; the rig written says "
          "{}x{})",
          r.source, size.width, size.height, cam.width, cam.height, cam.name, size.width,
          size.height);
      cam.width = size.width;
      cam.height = size.height;
    } else if (size.width != cam.width || size.height != cam.height) {
      throw fileError(r.source, "frames are " + std::to_string(size.width) + "x" +
                                    std::to_string(size.height) + " but the rig says " +
                                    std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                                    " for camera " + cam.name);
    }
    rig.cameras.push_back(cam);
  }
  int end = imp.end_frame;
  if (end < 0) {
    end = sources[0]->frameCount();
    for (const auto& s : sources) end = std::min(end, s->frameCount());
  }
  if (end <= imp.first_frame)
    throw Error("nothing to import: frames " + std::to_string(imp.first_frame) + ":" +
                std::to_string(end) + " (every camera must have frames there after its offset)");
  const int frames = end - imp.first_frame;
  rig.frame_count = frames;

  createOutputFolder(imp.out);
  writeRig((fs::path(imp.out) / "rig.yaml").string(), rig);
  ImportSummary summary;
  summary.cameras = static_cast<int>(sources.size());
  auto report = [&](const std::string& problem) {
    spdlog::warn("import: {}", problem);
    summary.problems.push_back(problem);
  };

  std::vector<SilhouetteExtractor> extractors;
  for (std::size_t c = 0; c < sources.size(); ++c) {
    const fs::path dir = fs::path(imp.out) / rig.cameras[c].name;
    fs::create_directories(dir / "image");
    if (!imp.silhouettes) continue;
    fs::create_directories(dir / "silhouette");
    cv::Mat background;
    const std::string& bg = imp.recordings[c].background;
    if (!bg.empty()) {
      if (fs::is_regular_file(bg))
        background = cv::imread(bg, cv::IMREAD_COLOR);  // an image, else a video
      if (background.empty()) {
        auto src = FrameSource::open(bg);
        background = medianOf(*src, 0, src->frameCount(), imp.median_frames, 1);
      }
      if (background.cols != rig.cameras[c].width || background.rows != rig.cameras[c].height)
        throw fileError(bg, "background is " + std::to_string(background.cols) + "x" +
                                std::to_string(background.rows) + " but camera " +
                                rig.cameras[c].name + " is " +
                                std::to_string(rig.cameras[c].width) + "x" +
                                std::to_string(rig.cameras[c].height));
    } else {
      background =
          medianOf(*sources[c], imp.first_frame, frames, imp.median_frames, imp.median_stride);
    }
    writeImageFile((dir / "background.png").string(), background);
    extractors.emplace_back(imp.extract, background);
  }

  const std::string ext = "." + imp.image_format;
  for (int i = 0; i < frames; ++i) {
    for (std::size_t c = 0; c < sources.size(); ++c) {
      std::string problem;
      const cv::Mat img = sources[c]->read(imp.first_frame + i, problem);
      if (img.empty()) {
        ++summary.camera_frames_missing;
        report("camera " + rig.cameras[c].name + ", frame " + std::to_string(i) + ": " + problem +
               "; left out");
        continue;
      }
      const fs::path dir = fs::path(imp.out) / rig.cameras[c].name;
      writeImageFile((dir / "image" / frameFileName(i, ext)).string(), img);
      if (imp.silhouettes)
        writeImageFile((dir / "silhouette" / frameFileName(i)).string(),
                       extractors[c].extract(img));
    }
    ++summary.frames;
    if (progress) progress(i + 1, frames);
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace voxcap

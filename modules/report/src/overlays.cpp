#include "voxcap/report/overlays.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "voxcap/plot/pose_overlay.h"

namespace fs = std::filesystem;

namespace voxcap {

std::vector<int> sampleFrames(const PoseTrack& track, int count) {
  std::vector<int> with_pose;
  for (const PoseRecord& r : track.frames)
    if (!r.pose.empty()) with_pose.push_back(r.frame);
  std::vector<int> out;
  if (with_pose.empty() || count <= 0) return out;
  for (int k = 0; k < count; ++k) {
    const int f = with_pose[static_cast<std::size_t>((with_pose.size() - 1) * (k + 0.5) / count)];
    if (out.empty() || out.back() != f) out.push_back(f);
  }
  return out;
}

OverlayOutputs writeOverlays(const Dataset& dataset, const PoseTrack& track, const std::string& dir,
                             const std::vector<int>& frames, bool video) {
  OverlayOutputs out;
  const Rig& rig = dataset.rig();
  std::vector<const PoseRecord*> chosen;
  for (const PoseRecord& r : track.frames)
    if (frames.empty() || std::find(frames.begin(), frames.end(), r.frame) != frames.end())
      chosen.push_back(&r);
  std::vector<cv::VideoWriter> writers(rig.cameras.size());
  for (std::size_t c = 0; c < rig.cameras.size(); ++c) {
    fs::create_directories(fs::path(dir) / rig.cameras[c].name);
    if (!video) continue;
    const cv::Size size(rig.cameras[c].width, rig.cameras[c].height);
    const double fps = track.fps > 0 ? track.fps : 30.0;
    const std::string mp4 = (fs::path(dir) / (rig.cameras[c].name + ".mp4")).string();
    const std::string avi = (fs::path(dir) / (rig.cameras[c].name + ".avi")).string();
    if (writers[c].open(mp4, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, size)) {
      out.videos.push_back(mp4);
    } else if (writers[c].open(avi, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, size)) {
      fs::remove(mp4);
      out.videos.push_back(avi);
    } else {
      spdlog::warn(
          "overlays: OpenCV cannot write a video here (neither MP4 nor MJPEG AVI); PNG frames "
          "only");
    }
  }
  for (const PoseRecord* r : chosen) {
    const FrameSet set = dataset.frame(r->frame);
    for (std::size_t c = 0; c < rig.cameras.size(); ++c) {
      const int ci = static_cast<int>(c);
      const cv::Mat& bg = !set.image(ci).empty() ? set.image(ci) : set.silhouette(ci);
      if (bg.empty())
        spdlog::warn("overlays: frame {}: camera {} has no image or silhouette; drawn on black",
                     r->frame, rig.cameras[c].name);
      const cv::Mat img =
          drawPoseOverlay(rig.cameras[c], bg, r->pose, r->model ? &*r->model : nullptr);
      const std::string path =
          (fs::path(dir) / rig.cameras[c].name / frameFileName(r->frame)).string();
      if (cv::imwrite(path, img))
        out.pngs.push_back(path);
      else
        spdlog::warn("overlays: {} could not be written", path);
      if (writers[c].isOpened()) writers[c].write(img);
    }
  }
  return out;
}

}  // namespace voxcap

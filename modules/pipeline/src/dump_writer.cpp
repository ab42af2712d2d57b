#include "voxcap/pipeline/dump_writer.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/io/cloud_io.h"
#include "voxcap/io/joints_csv.h"

namespace fs = std::filesystem;

namespace voxcap {
namespace {

std::string cameraFile(const std::string& dir, int frame, const std::string& camera,
                       const std::string& suffix) {
  return (fs::path(dir) / (frameFileName(frame, "") + "_" + camera + suffix + ".png")).string();
}

struct DumpVisitor {
  std::string dir;
  std::vector<std::string> written;

  void operator()(const FrameSet& f) {
    const Rig& rig = f.dataset().rig();
    for (int c = 0; c < f.cameraCount(); ++c) {
      const cv::Mat& img = f.image(c).empty() ? f.silhouette(c) : f.image(c);
      if (img.empty()) continue;
      written.push_back(cameraFile(dir, f.frame(), rig.cameras[c].name, ""));
      writeImageFile(written.back(), img);
    }
  }
  void operator()(const SilhouetteSet& s) {
    for (size_t c = 0; c < s.masks.size(); ++c) {
      const std::string cam = "cam" + std::to_string(c);
      if (!s.masks[c].empty()) {
        written.push_back(cameraFile(dir, s.frame, cam, ""));
        writeImageFile(written.back(), s.masks[c]);
      }
      if (c < s.labels.size() && !s.labels[c].empty()) {
        written.push_back(cameraFile(dir, s.frame, cam, "_labels"));
        writeImageFile(written.back(), colouriseLabels(s.labels[c]));
      }
    }
  }
  void operator()(const CloudPayload& c) {
    written.push_back((fs::path(dir) / frameFileName(c.frame, ".pcd")).string());
    savePcd(written.back(), c.cloud ? *c.cloud : LabelledCloud());
  }
  void operator()(const PosePayload& p) {
    written.push_back((fs::path(dir) / frameFileName(p.frame, ".csv")).string());
    writeTextFile(written.back(), jointsCsvHeader() + "\n" + jointsCsvRow(p.frame, p.pose) + "\n");
  }
};

}  // namespace

cv::Vec3b partColour(int part) {
  // BGR, distinct for the 10 parts; 0 (no part) is grey.
  static const cv::Vec3b kColours[11] = {
      {128, 128, 128}, {0, 215, 255}, {60, 60, 220}, {255, 120, 0},  {0, 180, 0},   {255, 0, 200},
      {0, 255, 120},   {200, 200, 0}, {0, 120, 255}, {160, 60, 160}, {40, 140, 140}};
  return part >= 0 && part <= 10 ? kColours[part] : cv::Vec3b(255, 255, 255);
}

cv::Mat colouriseLabels(const cv::Mat& labels) {
  cv::Mat out(labels.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      const int l = labels.at<uchar>(y, x);
      if (l) out.at<cv::Vec3b>(y, x) = partColour(l);
    }
  return out;
}

std::vector<std::string> writeDump(const Payload& payload, const std::string& dir) {
  DumpVisitor v{dir, {}};
  fs::create_directories(dir);
  std::visit(v, payload);
  return v.written;
}

}  // namespace voxcap

#pragma once
// One camera's recorded frames, from a folder of images or a video file (anything OpenCV's
// VideoCapture reads), with a frame offset for synchronisation: sequence frame f is the source's
// frame f + offset (0-based). Frames before the source's start or past its end are absent.

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace cv {
class VideoCapture;
}

namespace voxcap {

class FrameSource {
 public:
  // A folder (see framesOfFolder) or a video file. Throws voxcap::Error naming the path when it is
  // neither or cannot be read.
  static std::unique_ptr<FrameSource> open(const std::string& path, int offset = 0);
  virtual ~FrameSource() = default;

  const std::string& path() const { return path_; }
  int offset() const { return offset_; }
  // Frames of the source itself.
  virtual int sourceFrameCount() const = 0;
  // Sequence frames available from frame 0 on: sourceFrameCount() - offset (at least 0).
  int frameCount() const;
  // Sequence frame `frame` as 8-bit BGR; empty when absent or unreadable (see `problem`).
  cv::Mat read(int frame, std::string& problem);
  cv::Size frameSize();

 protected:
  FrameSource(std::string path, int offset) : path_(std::move(path)), offset_(offset) {}
  virtual cv::Mat readSource(int index, std::string& problem) = 0;

 private:
  std::string path_;
  int offset_;
};

// Whether a file name has an image extension OpenCV reads (png, jpg, jpeg, bmp, tif, tiff, pgm,
// ppm; any case).
bool isImageFile(const std::string& path);
// An 8-bit frame as BGR: colour as it is, grey and BGRA converted; empty for other types.
cv::Mat asBgr(const cv::Mat& frame);

// The image files of a folder per frame. Where every name ends in a distinct number ("000012.png",
// "shot_12.jpg"), frame i is the file numbered (smallest number + i) and a missing number is a gap
// (""), so a dropped frame stays dropped; otherwise the files in name order.
std::vector<std::string> framesOfFolder(const std::string& dir);

}  // namespace voxcap

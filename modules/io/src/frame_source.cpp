#include "voxcap/io/frame_source.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "voxcap/core/error.h"

namespace fs = std::filesystem;

namespace voxcap {
namespace {

// The number a file name ends with ("shot_0012.png" -> 12), or -1.
long long trailingNumber(const std::string& stem) {
  std::size_t i = stem.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(stem[i - 1]))) --i;
  if (i == stem.size() || stem.size() - i > 15) return -1;
  return std::stoll(stem.substr(i));
}

class FolderSource : public FrameSource {
 public:
  FolderSource(const std::string& dir, int offset)
      : FrameSource(dir, offset), files_(framesOfFolder(dir)) {
    if (files_.empty())
      throw fileError(dir, "no image files (png, jpg, bmp, tif, pgm, ppm) in this folder");
  }
  int sourceFrameCount() const override { return static_cast<int>(files_.size()); }

 protected:
  cv::Mat readSource(int index, std::string& problem) override {
    if (files_[index].empty()) {
      problem =
          path() + ": no file for frame " + std::to_string(index) + " (a gap in the numbering)";
      return {};
    }
    cv::Mat m;
    try {
      m = asBgr(cv::imread(files_[index], cv::IMREAD_UNCHANGED));
    } catch (const cv::Exception&) {
      m.release();
    }
    if (m.empty()) problem = files_[index] + ": unreadable or corrupt image";
    return m;
  }

 private:
  std::vector<std::string> files_;  // per source frame; "" for a gap
};

class VideoSource : public FrameSource {
 public:
  VideoSource(const std::string& file, int offset) : FrameSource(file, offset), capture_(file) {
    if (!capture_.isOpened())
      throw fileError(file,
                      "cannot be opened as a video (is the codec supported by this OpenCV build? "
                      "an image folder works too)");
    count_ = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_COUNT));
    if (count_ <= 0) {  // some containers do not say: count by reading
      cv::Mat m;
      count_ = 0;
      while (capture_.read(m)) ++count_;
      capture_.open(file);
    }
    if (count_ <= 0) throw fileError(file, "video has no frames");
  }
  int sourceFrameCount() const override { return count_; }

 protected:
  cv::Mat readSource(int index, std::string& problem) override {
    if (index != next_) {
      capture_.set(cv::CAP_PROP_POS_FRAMES, index);
      next_ = index;
    }
    cv::Mat m;
    const bool ok = capture_.read(m);
    ++next_;
    if (!ok || m.empty()) {
      problem = path() + ": frame " + std::to_string(index) + " cannot be decoded";
      return {};
    }
    return asBgr(m);
  }

 private:
  cv::VideoCapture capture_;
  int count_ = 0;
  int next_ = 0;
};

}  // namespace

bool isImageFile(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" ||
         ext == ".tiff" || ext == ".pgm" || ext == ".ppm";
}

cv::Mat asBgr(const cv::Mat& m) {
  if (m.empty() || m.type() == CV_8UC3) return m;
  cv::Mat out;
  if (m.type() == CV_8UC1)
    cv::cvtColor(m, out, cv::COLOR_GRAY2BGR);
  else if (m.type() == CV_8UC4)
    cv::cvtColor(m, out, cv::COLOR_BGRA2BGR);
  return out;
}

std::vector<std::string> framesOfFolder(const std::string& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && isImageFile(e.path().string())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<long long> numbers;
  for (const fs::path& p : files) numbers.push_back(trailingNumber(p.stem().string()));
  std::vector<long long> sorted = numbers;
  std::sort(sorted.begin(), sorted.end());
  const bool numbered =
      !files.empty() && sorted.front() >= 0 &&
      std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end() &&
      sorted.back() - sorted.front() < 10 * static_cast<long long>(files.size()) + 1000;
  std::vector<std::string> out;
  if (!numbered) {
    for (const fs::path& p : files) out.push_back(p.string());
    return out;
  }
  out.resize(static_cast<std::size_t>(sorted.back() - sorted.front() + 1));
  for (std::size_t i = 0; i < files.size(); ++i)
    out[static_cast<std::size_t>(numbers[i] - sorted.front())] = files[i].string();
  return out;
}

std::unique_ptr<FrameSource> FrameSource::open(const std::string& path, int offset) {
  if (fs::is_directory(path)) return std::make_unique<FolderSource>(path, offset);
  if (!fs::exists(path))
    throw fileError(path, "not found (give a video file or a folder of images)");
  return std::make_unique<VideoSource>(path, offset);
}

int FrameSource::frameCount() const { return std::max(0, sourceFrameCount() - offset_); }

cv::Mat FrameSource::read(int frame, std::string& problem) {
  const int index = frame + offset_;
  if (index < 0 || index >= sourceFrameCount()) {
    problem = path_ + ": has no frame " + std::to_string(index) + " (sequence frame " +
              std::to_string(frame) + ", offset " + std::to_string(offset_) + ")";
    return {};
  }
  return readSource(index, problem);
}

cv::Size FrameSource::frameSize() {
  for (int i = 0; i < std::min(sourceFrameCount(), 10); ++i) {
    std::string problem;
    const cv::Mat m = readSource(i, problem);
    if (!m.empty()) return m.size();
  }
  throw fileError(path_, "none of the first frames can be read");
}

}  // namespace voxcap

#pragma once
// Write-then-rename: a file is written under a temporary name in the same folder and renamed over
// the target only when complete, so an interrupted run never leaves half a file behind.

#include <string>

namespace cv {
class Mat;
}

namespace voxcap {

class AtomicFile {
 public:
  // Creates the parent folder if needed. The temporary name keeps the extension (image and YAML
  // writers pick their format from it): <dir>/.<stem>.partial<ext>.
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();  // removes the temporary file if commit() was not called
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& tempPath() const { return temp_; }
  const std::string& path() const { return path_; }
  void commit();  // renames the temporary file onto the target; throws voxcap::Error on failure

 private:
  std::string path_;
  std::string temp_;
  bool committed_ = false;
};

// Creates an output folder and its parents. Throws voxcap::Error naming the path when it, or a
// folder above it, is a file, or it cannot be created (`what`: the option that named it).
void createOutputFolder(const std::string& path, const std::string& what = "--out");

// Convenience: the whole text written atomically.
void writeTextFile(const std::string& path, const std::string& text);
// And read back whole; throws voxcap::Error("<path>: <problem>") when the file cannot be opened.
std::string readTextFile(const std::string& path, const std::string& problem = "cannot be opened");
// The JPEG quality of the colour frames written: about what a camera's or a video's frames keep.
constexpr int kJpegQuality = 95;
// An image written atomically with cv::imwrite (the format from the extension); throws
// voxcap::Error naming the file when it cannot be written. PNGs at zlib level 1 with libpng's
// own filters: a 656x490 mask then decodes in a fifth of the time OpenCV's default (RLE, Sub
// filter) takes, about 0.3 ms against 1.5, for a file a fifth larger; every frame of a run
// decodes one per camera. JPEGs at kJpegQuality.
void writeImageFile(const std::string& path, const cv::Mat& image);

}  // namespace voxcap

#include "voxcap/io/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <system_error>

#include "voxcap/core/error.h"

namespace fs = std::filesystem;

namespace voxcap {

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  const fs::path p(path);
  if (p.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(p.parent_path(), ec);
    if (ec) throw fileError(p.parent_path().string(), "cannot create folder: " + ec.message());
  }
  temp_ =
      (p.parent_path() / ("." + p.stem().string() + ".partial" + p.extension().string())).string();
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) throw fileError(path_, "cannot be written: " + ec.message());
  committed_ = true;
}

void createOutputFolder(const std::string& path, const std::string& what) {
  std::error_code ec;
  // The nearest part of the path that exists must be a folder.
  for (fs::path p = fs::absolute(path, ec); !p.empty(); p = p.parent_path()) {
    if (fs::exists(p, ec)) {
      if (!fs::is_directory(p, ec))
        throw fileError(p.string(), p == fs::absolute(path)
                                        ? "is a file, not a folder; " + what + " must name a folder"
                                        : "is a file, so " + what + " " + path +
                                              " cannot be created inside it");
      break;
    }
    if (p == p.parent_path()) break;
  }
  fs::create_directories(path, ec);
  if (ec) throw fileError(path, what + " cannot be created: " + ec.message());
}

void writeTextFile(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  {
    std::ofstream out(file.tempPath(), std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw fileError(path, "cannot be written");
  }
  file.commit();
}

std::string readTextFile(const std::string& path, const std::string& problem) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fileError(path, problem);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeImageFile(const std::string& path, const cv::Mat& image) {
  AtomicFile file(path);
  const std::string ext = fs::path(path).extension().string();
  std::vector<int> params;
  if (ext == ".png") params = {cv::IMWRITE_PNG_COMPRESSION, 1};
  if (ext == ".jpg" || ext == ".jpeg") params = {cv::IMWRITE_JPEG_QUALITY, kJpegQuality};
  if (!cv::imwrite(file.tempPath(), image, params)) throw fileError(path, "cannot be written");
  file.commit();
}

}  // namespace voxcap

#include "voxcap/io/dataset.h"

#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "voxcap/core/error.h"
#include "voxcap/io/rig_io.h"

namespace fs = std::filesystem;

namespace voxcap {

std::string frameFileName(int frame, const std::string& ext) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06d", frame);
  return buf + ext;
}

FrameSet::FrameSet(std::shared_ptr<const Dataset> dataset, int frame)
    : dataset_(std::move(dataset)),
      frame_(frame),
      slots_(std::make_shared<std::vector<Slot>>(dataset_->rig().cameras.size())) {}

int FrameSet::cameraCount() const { return static_cast<int>(slots_->size()); }

const cv::Mat& FrameSet::silhouette(int c) const {
  Slot& s = slots_->at(c);
  if (!s.silhouette_loaded) {
    s.silhouette = dataset_->loadSilhouette(c, frame_, s.problem);
    s.silhouette_loaded = true;
  }
  return s.silhouette;
}

const cv::Mat& FrameSet::image(int c) const {
  Slot& s = slots_->at(c);
  if (!s.image_loaded) {
    std::string problem;
    s.image = dataset_->loadImage(c, frame_, problem);
    if (s.problem.empty()) s.problem = problem;
    s.image_loaded = true;
  }
  return s.image;
}

const std::string& FrameSet::problem(int c) const { return slots_->at(c).problem; }

std::vector<std::string> FrameSet::problems() const {
  std::vector<std::string> out;
  for (const Slot& s : *slots_)
    if (!s.problem.empty()) out.push_back(s.problem);
  return out;
}

std::shared_ptr<Dataset> Dataset::open(const std::string& dir) {
  if (!fs::is_directory(dir)) throw fileError(dir, "dataset folder not found");
  std::shared_ptr<Dataset> ds(new Dataset());
  ds->dir_ = dir;
  ds->rig_ = readRig((fs::path(dir) / "rig.yaml").string());
  for (const Camera& cam : ds->rig_.cameras) {
    const fs::path cam_dir = fs::path(dir) / cam.name;
    if (!fs::is_directory(cam_dir))
      throw fileError(cam_dir.string(),
                      "camera folder of '" + cam.name + "' (listed in rig.yaml) not found");
  }
  ds->frame_count_ = ds->rig_.frame_count;
  if (ds->frame_count_ <= 0) {
    // Count the first camera's silhouettes: the highest index present + 1.
    int highest = -1;
    const fs::path sil = fs::path(dir) / ds->rig_.cameras.front().name / "silhouette";
    if (fs::is_directory(sil))
      for (const auto& e : fs::directory_iterator(sil)) {
        const std::string stem = e.path().stem().string();
        if (e.path().extension() == ".png" && stem.size() == 6 &&
            stem.find_first_not_of("0123456789") == std::string::npos)
          highest = std::max(highest, std::stoi(stem));
      }
    ds->frame_count_ = highest + 1;
  }
  return ds;
}

FrameSet Dataset::frame(int index) const { return FrameSet(shared_from_this(), index); }

std::string Dataset::silhouettePath(int camera, int frame) const {
  return (fs::path(dir_) / rig_.cameras.at(camera).name / "silhouette" / frameFileName(frame))
      .string();
}

std::string Dataset::imagePath(int camera, int frame) const {
  const fs::path base = fs::path(dir_) / rig_.cameras.at(camera).name / "image";
  for (const char* ext : {".png", ".jpg"}) {
    const fs::path p = base / frameFileName(frame, ext);
    if (fs::exists(p)) return p.string();
  }
  return "";
}

namespace {

cv::Mat loadChecked(const std::string& path, int flags, const Camera& cam, std::string& problem) {
  if (!fs::exists(path)) {
    problem = path + ": missing (dropped frame); camera " + cam.name + " left out of this frame";
    return {};
  }
  cv::Mat m;
  try {
    m = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    m.release();
  }
  if (m.empty()) {
    problem =
        path + ": unreadable or corrupt image; camera " + cam.name + " left out of this frame";
    return {};
  }
  if (m.cols != cam.width || m.rows != cam.height) {
    problem = path + ": image is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
              " but rig.yaml says " + std::to_string(cam.width) + "x" + std::to_string(cam.height) +
              " for camera " + cam.name;
    return {};
  }
  return m;
}

}  // namespace

cv::Mat Dataset::loadSilhouette(int camera, int frame, std::string& problem) const {
  const std::string path = silhouettePath(camera, frame);
  cv::Mat m = loadChecked(path, cv::IMREAD_UNCHANGED, rig_.cameras.at(camera), problem);
  if (!m.empty() && m.type() != CV_8UC1) {
    problem = path + ": silhouettes must be 8-bit single-channel masks";
    return {};
  }
  return m;
}

cv::Mat Dataset::loadImage(int camera, int frame, std::string& problem) const {
  const std::string path = imagePath(camera, frame);
  if (path.empty()) return {};
  return loadChecked(path, cv::IMREAD_COLOR, rig_.cameras.at(camera), problem);
}

cv::Mat Dataset::background(int camera) const {
  const fs::path p = fs::path(dir_) / rig_.cameras.at(camera).name / "background.png";
  if (!fs::exists(p)) return {};
  std::string problem;
  cv::Mat m = loadChecked(p.string(), cv::IMREAD_COLOR, rig_.cameras.at(camera), problem);
  if (m.empty()) throw Error(problem);
  return m;
}

bool Dataset::hasTruth() const { return fs::exists(fs::path(dir_) / "joints.csv"); }

std::vector<PoseRow> Dataset::truth() const {
  return readJointsCsv((fs::path(dir_) / "joints.csv").string());
}

}  // namespace voxcap

#pragma once
// Reader for the multi-view dataset format (../shared/spec/dataset-format.md).
//
// Opening reads and validates rig.yaml; frames are loaded lazily, file by file, when a stage asks.
// A camera's frame that is missing or unreadable is reported (problem text naming the file) and
// that camera is left out of the frame; the rest of the frame and of the sequence is unaffected.

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "voxcap/core/camera.h"
#include "voxcap/io/joints_csv.h"

namespace voxcap {

class Dataset;

// The six-digit frame file name of the spec: 12 -> "000012.png".
std::string frameFileName(int frame, const std::string& ext = ".png");

// One frame of every camera. Images are read on first access and kept; copies share what is loaded.
class FrameSet {
 public:
  FrameSet(std::shared_ptr<const Dataset> dataset, int frame);

  int frame() const { return frame_; }
  const Dataset& dataset() const { return *dataset_; }
  int cameraCount() const;

  // The silhouette mask (CV_8UC1, >0 person) of camera c; empty if this camera lacks it.
  const cv::Mat& silhouette(int c) const;
  // The colour frame (CV_8UC3, BGR) of camera c; empty if absent.
  const cv::Mat& image(int c) const;
  // Why camera c has no silhouette (or image) for this frame; empty when it has one.
  const std::string& problem(int c) const;
  // Every problem met so far in this frame, one line each.
  std::vector<std::string> problems() const;

 private:
  struct Slot {
    bool silhouette_loaded = false, image_loaded = false;
    cv::Mat silhouette, image;
    std::string problem;
  };
  std::shared_ptr<const Dataset> dataset_;
  int frame_;
  std::shared_ptr<std::vector<Slot>> slots_;
};

class Dataset : public std::enable_shared_from_this<Dataset> {
 public:
  // Throws voxcap::Error naming the file for a missing folder or a bad rig.yaml.
  static std::shared_ptr<Dataset> open(const std::string& dir);

  const std::string& dir() const { return dir_; }
  const Rig& rig() const { return rig_; }
  // frame_count from rig.yaml, or (when absent or 0) the frames found in the first camera.
  int frameCount() const { return frame_count_; }
  FrameSet frame(int index) const;

  std::string silhouettePath(int camera, int frame) const;
  // The colour frame's path (.png, else .jpg), or "" if neither exists.
  std::string imagePath(int camera, int frame) const;
  // Loads one camera's background.png; empty if absent.
  cv::Mat background(int camera) const;
  bool hasTruth() const;
  std::vector<PoseRow> truth() const;  // joints.csv, throws if absent or malformed

  // Loads a mask file and checks it against the rig; on failure returns empty and sets `problem`.
  cv::Mat loadSilhouette(int camera, int frame, std::string& problem) const;
  cv::Mat loadImage(int camera, int frame, std::string& problem) const;

 private:
  Dataset() = default;
  std::string dir_;
  Rig rig_;
  int frame_count_ = 0;
};

}  // namespace voxcap

#pragma once
// Silhouettes scored against true masks: intersection over union, the fraction of the person
// missed and the fraction of the extracted mask that is not the person; per mask and over a
// dataset (`voxcap masks`).

#include <opencv2/core.hpp>
#include <set>
#include <string>
#include <vector>

namespace voxcap {

struct MaskScore {
  double iou = 0.0;             // |E and T| / |E or T|; 1 when both are empty
  double missed = 0.0;          // |T not E| / |T| (0 when T is empty)
  double false_positive = 0.0;  // |E not T| / |E| (0 when E is empty)
};

// An extracted mask against the true one (both CV_8UC1, non-zero person, one size; throws
// voxcap::Error otherwise).
MaskScore scoreMask(const cv::Mat& estimate, const cv::Mat& truth);
// Intersection over union of two single-channel masks of one size (>0 set, any depth); 1 when both
// are empty.
double maskIoU(const cv::Mat& a, const cv::Mat& b);

struct MaskScoreRow {
  int frame = 0;
  std::string camera;
  MaskScore score;
};

struct MaskScoreSummary {
  int masks = 0;    // scored
  int missing = 0;  // true masks without an extracted one (scored as IoU 0, all missed)
  double iou_mean = 0.0, iou_p10 = 0.0, missed_mean = 0.0, false_positive_mean = 0.0;
};
MaskScoreSummary summariseMaskScores(const std::vector<MaskScoreRow>& rows, int missing);

// Every true mask of the dataset at `dataset_dir` against the extracted masks in `estimate_dir`,
// named as silhouette.extract's dump writes them (<frame>_cam<i>.png, i the camera's index in
// rig.yaml). Throws voxcap::Error naming the folder when it holds no mask at all.
std::vector<MaskScoreRow> scoreDatasetMasks(const std::string& dataset_dir,
                                            const std::string& estimate_dir, int* missing);

// The frames of the dataset at `dataset_dir` in which every true joint (joints.csv) lies inside the
// rig's capture volume: the subject as far as the cameras decide together (view_consistency.h
// tries no point outside the volume) and as far as carving goes. Empty when the dataset has no
// truth or its rig no volume.
std::set<int> framesInsideVolume(const std::string& dataset_dir);

}  // namespace voxcap

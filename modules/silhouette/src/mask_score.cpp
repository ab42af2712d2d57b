#include "voxcap/silhouette/mask_score.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "voxcap/core/error.h"
#include "voxcap/io/dataset.h"

namespace fs = std::filesystem;

namespace voxcap {

MaskScore scoreMask(const cv::Mat& estimate, const cv::Mat& truth) {
  if (estimate.type() != CV_8UC1 || truth.type() != CV_8UC1 || estimate.size() != truth.size())
    throw Error("mask score: the masks must be 8-bit single-channel images of one size (" +
                std::to_string(estimate.cols) + "x" + std::to_string(estimate.rows) + " against " +
                std::to_string(truth.cols) + "x" + std::to_string(truth.rows) + ")");
  const cv::Mat e = estimate > 0, t = truth > 0;
  const double both = cv::countNonZero(e & t), either = cv::countNonZero(e | t);
  const double ne = cv::countNonZero(e), nt = cv::countNonZero(t);
  MaskScore s;
  s.iou = either > 0 ? both / either : 1.0;
  s.missed = nt > 0 ? (nt - both) / nt : 0.0;
  s.false_positive = ne > 0 ? (ne - both) / ne : 0.0;
  return s;
}

double maskIoU(const cv::Mat& a, const cv::Mat& b) { return scoreMask(a > 0, b > 0).iou; }

MaskScoreSummary summariseMaskScores(const std::vector<MaskScoreRow>& rows, int missing) {
  MaskScoreSummary out;
  out.masks = static_cast<int>(rows.size());
  out.missing = missing;
  std::vector<double> iou;
  for (const MaskScoreRow& r : rows) {
    iou.push_back(r.score.iou);
    out.missed_mean += r.score.missed;
    out.false_positive_mean += r.score.false_positive;
  }
  for (int k = 0; k < missing; ++k) iou.push_back(0.0);
  if (iou.empty()) return out;
  const double n = static_cast<double>(iou.size());
  out.missed_mean = (out.missed_mean + missing) / n;
  out.false_positive_mean /= std::max(1.0, static_cast<double>(rows.size()));
  for (double v : iou) out.iou_mean += v / n;
  std::sort(iou.begin(), iou.end());
  out.iou_p10 = iou[static_cast<std::size_t>(0.1 * (iou.size() - 1))];
  return out;
}

std::vector<MaskScoreRow> scoreDatasetMasks(const std::string& dataset_dir,
                                            const std::string& estimate_dir, int* missing) {
  if (!fs::is_directory(estimate_dir))
    throw fileError(estimate_dir, "not a folder of extracted masks");
  const std::shared_ptr<Dataset> dataset = Dataset::open(dataset_dir);
  const Rig& rig = dataset->rig();
  std::vector<MaskScoreRow> rows;
  int absent = 0;
  for (int f = 0; f < dataset->frameCount(); ++f)
    for (int c = 0; c < static_cast<int>(rig.cameras.size()); ++c) {
      std::string problem;
      const cv::Mat truth = dataset->loadSilhouette(c, f, problem);
      if (truth.empty()) continue;  // nothing to score against
      const fs::path path =
          fs::path(estimate_dir) / (frameFileName(f, "") + "_cam" + std::to_string(c) + ".png");
      const cv::Mat estimate =
          fs::exists(path) ? cv::imread(path.string(), cv::IMREAD_GRAYSCALE) : cv::Mat();
      if (estimate.empty()) {
        ++absent;
        continue;
      }
      try {
        rows.push_back({f, rig.cameras[c].name, scoreMask(estimate, truth)});
      } catch (const Error& e) {
        throw fileError(path.string(), e.what());
      }
    }
  if (rows.empty())
    throw fileError(estimate_dir,
                    "no extracted mask matches a true mask of " + dataset_dir +
                        " (expected <frame>_cam<i>.png, as silhouette.extract dumps them)");
  if (missing) *missing = absent;
  return rows;
}

std::set<int> framesInsideVolume(const std::string& dataset_dir) {
  const std::shared_ptr<Dataset> dataset = Dataset::open(dataset_dir);
  std::set<int> out;
  const std::optional<Box3d>& volume = dataset->rig().volume;
  if (!dataset->hasTruth() || !volume || !volume->valid()) return out;
  for (const PoseRow& row : dataset->truth()) {
    bool inside = !row.pose.empty();
    for (int j = 0; j < kNumJoints && inside; ++j) {
      const Eigen::Vector3d& x = row.pose.position[j];
      inside = !row.pose.valid[j] || ((x.array() >= volume->min.array()).all() &&
                                      (x.array() <= volume->max.array()).all());
    }
    if (inside) out.insert(row.frame);
  }
  return out;
}

}  // namespace voxcap

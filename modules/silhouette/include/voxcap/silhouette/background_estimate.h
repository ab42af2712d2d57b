#pragma once
// A background for every camera from the capture itself, when no empty-scene plate exists. The
// per-pixel median of frames keeps a ghost of a subject who stays in one place, so the cameras
// decide together when each pixel shows the scene behind the subject:
//   1. every sample frame's masks against the median (all components kept);
//   2. per sample, a coarse visual hull inside the rig's volume (people and objects outside it
//      carve nothing) whose convex hull, projected into each view, covers where the subject may
//      be: it spans what the masks lose between the parts they find, such as a torso that the
//      ghost hides between a head and legs that move;
//   3. per pixel, the median of the samples that the covers leave it free in.
// A pixel that every sample covers is undecided, not background: no frame shows what lies behind
// it. silhouette.extract lets each frame's colours decide it (colour_decision.h), or the other
// views (view_consistency.h).

#include <opencv2/core.hpp>
#include <vector>

#include "voxcap/core/camera.h"
#include "voxcap/silhouette/extractor.h"

namespace voxcap {

// Cells of the coarse hull at most: each sample projects every cell into every camera, so a larger
// volume or finer cell is refused before the estimate starts.
constexpr double kMaxHullCells = 2e7;

struct EstimatedBackground {
  cv::Mat image;      // CV_8UC3
  cv::Mat undecided;  // CV_8UC1, 255 where every sample is covered
  double undecided_fraction = 0;
};

// `samples[c][k]`: camera c's colour frame of sample k (all cameras' k-th frames are the same
// instant; an empty Mat where the camera lacks it). `extract`: the static model's foreground test
// and clean-up for the masks of step 1. `cell_size`: metres, the coarse hull's cells. Throws
// voxcap::Error when a camera has no sample at all.
std::vector<EstimatedBackground> estimateBackgrounds(
    const Rig& rig, const Box3d& volume, const std::vector<std::vector<cv::Mat>>& samples,
    const ExtractorOptions& extract, double cell_size);

// Step 2 for one instant: per camera (CV_8UC1, 255 covered), the convex hull of the coarse visual
// hull's cells projected into the camera. A cell is in the hull when at most one view misses it
// (out of its image counts as a miss) and at least two see it in their masks.
std::vector<cv::Mat> hullCover(const Rig& rig, const Box3d& volume,
                               const std::vector<cv::Mat>& masks, double cell_size);

}  // namespace voxcap

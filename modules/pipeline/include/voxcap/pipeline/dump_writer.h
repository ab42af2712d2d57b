#pragma once
// Writes any payload for inspection: the one writer over the payload types (the runner calls it for
// every stage with `dump: true`). Files go to <dir>/<frame>.<ext>, or <dir>/<frame>_<camera>.png:
//   frame set      -> colour frames (or the dataset silhouettes) as PNG per camera
//   silhouette set -> masks as PNG per camera, plus <frame>_<camera>_labels.png when labelled
//   labelled cloud -> binary PCD with `label` and `voxel_class` (pcl_viewer colours by label)
//   pose           -> CSV in the joints.csv format (header + one row)

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "voxcap/pipeline/payload.h"

namespace voxcap {

// Paths written, for logs and tests.
std::vector<std::string> writeDump(const Payload& payload, const std::string& dir);

// A colour image of a body-part label image (CV_8UC1 ids) for viewing: one colour per part.
cv::Mat colouriseLabels(const cv::Mat& labels);
cv::Vec3b partColour(int part);

}  // namespace voxcap

#pragma once
// An initialisation from the detected extremities (ours, beyond paper Sec. 3), in whatever pose the
// subject stands: the head, hands and feet found in the carved volume (detection/extremities.h)
// place a template of the subject's size, each limb reaching for its detected wrist or ankle. Left
// from right and the facing are not known from the detection, so several hypotheses are fitted
// (articulated_fit.h) and the one with the lowest cost is kept: every heading of a circle, with
// each assignment of the two hands and the two feet to the left and right side.

#include <string>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/camera.h"
#include "voxcap/core/voxel_grid.h"
#include "voxcap/detection/extremities.h"

namespace voxcap {

struct DetectionInit {
  bool ok = false;
  std::string reason;  // why not, when !ok
  Skeleton pose;
  BodyModel model;
  double height = 0.0;      // the subject's, as given or as measured along the body
  double cost = 0.0;        // the kept hypothesis' fit cost (articulated_fit.h)
  int hypotheses = 0;       // fitted in all
  BodyDetection detection;  // what the hypotheses were built from
};

struct DetectionInitOptions {
  // Facings tried, evenly round the circle. The fit hardly turns a round torso about its axis, so
  // a start keeps about the heading it was tried at (docs/method.md, "The turn about the body's
  // axis").
  int headings = 16;
  int refined = 4;      // hypotheses, the lowest-cost at the start, fitted to the end
  int iterations = 20;  // of each refined fit
  double height = 0.0;  // the subject's, if known (0: from the detection)
  Box3d volume;         // the carved volume, if known (articulated_fit.h)
};

// `rays`: the frame's silhouette rays (silhouette_rays.h), for the fit's silhouette term.
DetectionInit initFromDetection(const LabelledCloud& cloud, const VoxelGrid& grid,
                                const DetectionInitOptions& options = {},
                                const std::vector<Ray>& rays = {});

}  // namespace voxcap

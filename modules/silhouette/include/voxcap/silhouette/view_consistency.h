#pragma once
// The cameras decide together what one camera doubts (issue 28, item 3). A pixel that the colour
// tests call a shadow where the background has no texture to confirm it is doubted: a flat wall
// dimmed by a shadow and a shirt of the wall's colour look alike there. The doubted pixel is the
// person when its ray, inside the capture volume, meets a point that every other camera sees as
// the person or doubts too, and at least one of them sees as the person for certain. A cast shadow
// is doubted (or background) in every view, so it never becomes the person; a shirt seen against
// the textured floor or a poster by another camera does.
// A camera may also have no evidence at a pixel (`unknown`: a background estimate that no frame
// showed uncovered, background_estimate.h). Such a pixel is doubted in its own view; in the
// others it neither confirms nor refutes, and a point that every other camera sees as unknown is
// the person's: none can say otherwise, and calling it background would carve the subject away.

#include <opencv2/core.hpp>
#include <vector>

#include "voxcap/core/camera.h"

namespace voxcap {

struct ViewConsistencyOptions {
  double step = 0.03;  // metres between the points tried along a doubted pixel's ray
  int stride = 2;      // doubted pixels decided on a grid this many pixels apart, blocks filled
  // Points lower than this (metres) are not tried: a cast shadow lies on the floor, and a ray
  // through it passes by the feet, which the other views see, just above it.
  double floor_clearance = 0.0;
  // A shadow lies on a surface: a doubted pixel whose ray meets the floor (z = 0) where every
  // other camera that sees that spot calls it shadow is a shadow cast on the floor, whatever the
  // points above it say (needs each camera's shadows).
  bool floor_shadows = false;
};

// `masks`: each camera's certain person pixels (CV_8UC1, non-zero; an empty Mat: a camera left
// out), extended in place by the doubted pixels the others confirm; `doubts`: each camera's
// doubted pixels (empty: none). Returns the doubted pixels turned into the person, over all
// cameras.
// `unknown` (empty, or empty Mats: none): each camera's pixels without evidence, doubted too.
// `shadows` (for ViewConsistencyOptions::floor_shadows): each camera's shadow pixels, the doubted
// ones and those the texture confirmed.
long resolveDoubts(const Rig& rig, const Box3d& volume, std::vector<cv::Mat>& masks,
                   const std::vector<cv::Mat>& doubts, const ViewConsistencyOptions& options,
                   const std::vector<cv::Mat>& unknown = {},
                   const std::vector<cv::Mat>& shadows = {});

}  // namespace voxcap

#pragma once
// Static background subtraction for colour frames: a background image (the dataset's
// background.png, or the per-pixel median of frames of the sequence), a colour-distance threshold,
// and shadow suppression. A cast shadow dims the background by a bounded ratio and keeps its colour
// (a chromaticity test: Horprasert et al., ICCV FRAME-RATE workshop 1999, in its simplest form) and
// its texture: over a small window the frame correlates with the background (normalised
// cross-correlation), which a person in front of it does not. Where the background has no texture
// to compare, the colour tests alone decide.

#include <opencv2/core.hpp>
#include <vector>

namespace voxcap {

struct ForegroundOptions {
  double threshold = 30.0;  // BGR distance (0..441) above which a pixel differs from the background
  // Hysteresis: a pixel whose distance lies between this and `threshold`, and whose chromaticity
  // differs from the background's, is the person's too when it touches, through such pixels, one
  // over `threshold` (a forearm of the wall's brightness joined to its hand); 0: off.
  double weak_threshold = 10.0;
  // Whether the weak differences are in use (weak_threshold in (0, threshold)), and the least
  // distance at which any pixel is the person's: weak_threshold then, else threshold.
  bool hysteresis() const { return weak_threshold > 0 && weak_threshold < threshold; }
  double weakestLevel() const { return hysteresis() ? weak_threshold : threshold; }
  bool suppress_shadows = true;
  double shadow_min_brightness =
      0.35;  // a shadow keeps this much of the background's brightness, at least...
  double shadow_max_brightness = 0.92;  // ...and at most this much
  double shadow_max_chroma =
      0.035;                   // and its normalised rgb differs from the background's by under this
  bool shadow_texture = true;  // a shadow must also keep the background's texture
  int shadow_window_px = 3;    // the texture test's window: (2 r + 1)^2 pixels
  double shadow_min_ncc = 0.5;  // the frame's correlation with the background there, at least
  // ...and at least this many of its standard errors under unrelated images (1 / sqrt(n - 1) for a
  // window of n shadow pixels), so that a few pixels' chance correlation confirms no shadow; 0:
  // off.
  double shadow_min_significance = 3.0;
  // The background's grey standard deviation over the window below which it has no texture to
  // compare (sensor noise alone): the colour tests decide there.
  double shadow_min_contrast = 5.0;
};

// Per-pixel, per-channel median of same-size CV_8UC3 frames (throws voxcap::Error if they differ or
// there are none). A person who moves is in no pixel for more than half of well-spread frames.
cv::Mat medianBackground(const std::vector<cv::Mat>& frames);

// Frame indices for a median background: `count` frames spread `stride` apart from frame 0, within
// `frame_count` (fewer when the sequence is short).
std::vector<int> medianFrameIndices(int frame_count, int count, int stride);

// The raw foreground (CV_8UC1, 255 person) of a CV_8UC3 frame against its background, with the
// weak differences that touch it (ForegroundOptions::weak_threshold); pixels that pass the
// distance test but look like a shadow go to `shadows` (if given) instead. `doubted` (if
// given): the shadows that only the colour tests decided, the background having no texture there
// to confirm them (view_consistency.h lets the other cameras decide those).
cv::Mat subtractBackground(const cv::Mat& image, const cv::Mat& background,
                           const ForegroundOptions& options, cv::Mat* shadows = nullptr,
                           cv::Mat* doubted = nullptr);

// Colour known at half the resolution of brightness (JPEG's and video's 4:2:0 chroma) bleeds a
// pixel across every edge, so a person's colour marks a ring of background round him. Takes out of
// `mask` (CV_8UC1) the pixels of its outline (with a neighbour outside it, 8-connected) whose
// brightness alone does not differ from `background`'s by `level` (the difference's component
// along the grey axis, in the units of the BGR distance), except where `skip` is set. One pixel:
// the colour's own resolution.
void dropColourOnlyOutline(cv::Mat& mask, const cv::Mat& image, const cv::Mat& background,
                           double level, const cv::Mat& skip = cv::Mat());

}  // namespace voxcap

#include "voxcap/silhouette/background.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "voxcap/core/error.h"

namespace voxcap {

cv::Mat medianBackground(const std::vector<cv::Mat>& frames) {
  if (frames.empty()) throw Error("median background: no frames");
  const cv::Size size = frames[0].size();
  for (const cv::Mat& f : frames)
    if (f.size() != size || f.type() != CV_8UC3)
      throw Error("median background: frames differ in size or are not 8-bit colour");
  cv::Mat out(size, CV_8UC3);
  const std::size_t n = frames.size();
  std::vector<uchar> values(n);
  for (int y = 0; y < size.height; ++y) {
    std::vector<const cv::Vec3b*> rows(n);
    for (std::size_t i = 0; i < n; ++i) rows[i] = frames[i].ptr<cv::Vec3b>(y);
    cv::Vec3b* dst = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < size.width; ++x)
      for (int k = 0; k < 3; ++k) {
        for (std::size_t i = 0; i < n; ++i) values[i] = rows[i][x][k];
        std::nth_element(values.begin(), values.begin() + n / 2, values.end());
        dst[x][k] = values[n / 2];
      }
  }
  return out;
}

std::vector<int> medianFrameIndices(int frame_count, int count, int stride) {
  std::vector<int> out;
  for (int i = 0; i < count && i * stride < frame_count; ++i) out.push_back(i * stride);
  return out;
}

namespace {

// What the colour tests say of a pixel.
enum : uchar { kBackground = 0, kShadowByColour = 1, kPerson = 2, kWeak = 3 };

// A window with fewer shadows by colour than this has too few to compare textures over.
constexpr double kMinTexturePixels = 6;

// The normalised cross-correlation of a frame's and its background's grey levels over a window,
// taken over the window's shadows by colour alone (`use` non-zero): a window at a shadow's edge or
// beside the person sees only the shadow; one on a shirt that the colour tests take for shadow sees
// only the shirt. Summed directly per pixel asked: the shadows by colour are few.
class WindowCorrelation {
 public:
  WindowCorrelation(const cv::Mat& image, const cv::Mat& background, const cv::Mat& use, int radius)
      : use_(use), r_(radius) {
    cv::cvtColor(image, a_, cv::COLOR_BGR2GRAY);
    cv::cvtColor(background, b_, cv::COLOR_BGR2GRAY);
  }
  // The correlation over the window at (x, y) (clipped to the image), and the background's
  // standard deviation there.
  void at(int x, int y, double& ncc, double& background_std) const {
    double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    for (int v = std::max(0, y - r_); v <= std::min(a_.rows - 1, y + r_); ++v) {
      const uchar* a = a_.ptr<uchar>(v);
      const uchar* b = b_.ptr<uchar>(v);
      const uchar* m = use_.ptr<uchar>(v);
      for (int u = std::max(0, x - r_); u <= std::min(a_.cols - 1, x + r_); ++u) {
        if (!m[u]) continue;
        const double i = a[u], j = b[u];
        n += 1;
        sa += i;
        sb += j;
        saa += i * i;
        sbb += j * j;
        sab += i * j;
      }
    }
    if (n < kMinTexturePixels) {
      ncc = background_std = 0.0;
      return;
    }
    const double va = saa - sa * sa / n, vb = sbb - sb * sb / n, cab = sab - sa * sb / n;
    background_std = std::sqrt(std::max(0.0, vb) / n);
    ncc = va > 0 && vb > 0 ? cab / std::sqrt(va * vb) : 0.0;
  }

 private:
  cv::Mat a_, b_, use_;
  int r_;
};

// `strong` extended by the pixels of `weak` that reach it through `weak` (8-connected).
void keepTouching(cv::Mat& strong, const cv::Mat& weak) {
  cv::Mat labels;
  const int n = cv::connectedComponents(strong | weak, labels, 8, CV_32S);
  std::vector<uchar> touches(n, 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const uchar* s = strong.ptr<uchar>(y);
    for (int x = 0; x < labels.cols; ++x)
      if (s[x]) touches[l[x]] = 1;
  }
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const uchar* w = weak.ptr<uchar>(y);
    uchar* s = strong.ptr<uchar>(y);
    for (int x = 0; x < labels.cols; ++x)
      if (w[x] && touches[l[x]]) s[x] = 255;
  }
}

}  // namespace

cv::Mat subtractBackground(const cv::Mat& image, const cv::Mat& background,
                           const ForegroundOptions& o, cv::Mat* shadows, cv::Mat* doubted) {
  if (image.type() != CV_8UC3 || background.type() != CV_8UC3 || image.size() != background.size())
    throw Error(
        "background subtraction: the frame and its background must be 8-bit colour images of one "
        "size");
  // The colour tests first: distance, then a shadow's brightness ratio and chromaticity.
  cv::Mat kind(image.size(), CV_8UC1, cv::Scalar(kBackground));
  const double t2 = o.threshold * o.threshold;
  const double weak2 = o.weak_threshold > 0 && o.weak_threshold < o.threshold
                           ? o.weak_threshold * o.weak_threshold
                           : t2;
  for (int y = 0; y < image.rows; ++y) {
    const cv::Vec3b* in = image.ptr<cv::Vec3b>(y);
    const cv::Vec3b* bg = background.ptr<cv::Vec3b>(y);
    uchar* out = kind.ptr<uchar>(y);
    for (int x = 0; x < image.cols; ++x) {
      double d2 = 0, ib = 0, bb = 0, is = 0, bs = 0;
      for (int k = 0; k < 3; ++k) {
        const double i = in[x][k], b = bg[x][k];
        d2 += (i - b) * (i - b);
        ib += i * b;
        bb += b * b;
        is += i;
        bs += b;
      }
      if (d2 <= weak2) continue;
      out[x] = d2 > t2 ? kPerson : kWeak;
      const bool weak = out[x] == kWeak;
      if ((!o.suppress_shadows && !weak) || bb <= 0 || is <= 0) {
        if (weak) out[x] = kBackground;  // no chromaticity to tell a change of colour by
        continue;
      }
      const double brightness = ib / bb;  // the scale that best maps the background onto the pixel
      double chroma2 = 0;
      for (int k = 0; k < 3; ++k) {
        const double c = in[x][k] / is - bg[x][k] / bs;
        chroma2 += c * c;
      }
      const bool same_chroma = chroma2 <= o.shadow_max_chroma * o.shadow_max_chroma;
      if (weak) {
        // A weak difference that keeps the background's chromaticity is the background dimmed or
        // brightened (a shadow's faint edge, the exposure's drift): only a change of colour makes
        // it the person's.
        if (same_chroma) out[x] = kBackground;
      } else if (brightness >= o.shadow_min_brightness && brightness <= o.shadow_max_brightness &&
                 same_chroma) {
        out[x] = kShadowByColour;
      }
    }
  }
  // Then the texture test on the shadows by colour.
  std::unique_ptr<WindowCorrelation> texture;
  if (o.suppress_shadows && o.shadow_texture)
    texture = std::make_unique<WindowCorrelation>(image, background, kind == kShadowByColour,
                                                  o.shadow_window_px);
  cv::Mat fg(image.size(), CV_8UC1, cv::Scalar(0));
  if (shadows) shadows->create(image.size(), CV_8UC1), shadows->setTo(0);
  if (doubted) doubted->create(image.size(), CV_8UC1), doubted->setTo(0);
  for (int y = 0; y < image.rows; ++y) {
    const uchar* k = kind.ptr<uchar>(y);
    uchar* out = fg.ptr<uchar>(y);
    for (int x = 0; x < image.cols; ++x) {
      if (k[x] == kBackground || k[x] == kWeak) continue;
      bool shadow = k[x] == kShadowByColour, confirmed = false;
      if (shadow && texture) {
        double ncc = 0, contrast = 0;
        texture->at(x, y, ncc, contrast);
        confirmed = contrast >= o.shadow_min_contrast && ncc >= o.shadow_min_ncc;
        shadow = contrast < o.shadow_min_contrast || confirmed;
      }
      if (shadow && !confirmed && doubted) doubted->at<uchar>(y, x) = 255;
      if (shadow) {
        if (shadows) shadows->at<uchar>(y, x) = 255;
      } else {
        out[x] = 255;
      }
    }
  }
  // Not opened first: the rim of weak pixels round the person (its edge's blend with the
  // background) is what a thin limb needs most (docs/method.md).
  if (weak2 < t2) keepTouching(fg, kind == kWeak);
  return fg;
}

}  // namespace voxcap

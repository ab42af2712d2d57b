#include "voxcap/silhouette/background.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <opencv2/core/hal/intrin.hpp>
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

// What the tests say of a pixel: the distance test's verdict first (background, weak, over the
// threshold), then the colour and texture tests'.
enum : uchar {
  kBackground = 0,
  kWeakByDistance = 1,  // between the weak threshold and the threshold, not yet asked its colour
  kOverThreshold = 2,
  kShadowByColour = 3,
  kPerson = 4,
  kWeak = 5,  // weak, of another chromaticity than the background's
};

// A window with fewer shadows by colour than this has too few to compare textures over.
constexpr int kMinTexturePixels = 6;

// Integer sums of grey levels over a set of pixels (exact).
struct GreySums {
  std::int64_t n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  void add(const GreySums& o, int sign) {
    n += sign * o.n;
    sa += sign * o.sa;
    sb += sign * o.sb;
    saa += sign * o.saa;
    sbb += sign * o.sbb;
    sab += sign * o.sab;
  }
};

// The normalised cross-correlation of a frame's and its background's grey levels over a window,
// taken over the window's shadows by colour alone: a window at a shadow's edge or
// beside the person sees only the shadow; one on a shirt that the colour tests take for shadow sees
// only the shirt. The window's sums are kept from one pixel asked to its right-hand neighbour (a
// column leaves, one enters), as the shadows are asked in raster order.
class WindowCorrelation {
 public:
  // Over `box`, the box of the shadows by colour in `kind`, grown by the window: there are none
  // outside it.
  WindowCorrelation(const cv::Mat& image, const cv::Mat& background, const cv::Mat& kind,
                    const cv::Rect& box, int radius)
      : r_(radius) {
    box_ = cv::Rect(box.x - r_, box.y - r_, box.width + 2 * r_, box.height + 2 * r_) &
           cv::Rect(0, 0, kind.cols, kind.rows);
    kind_ = kind(box_);
    cv::cvtColor(image(box_), a_, cv::COLOR_BGR2GRAY);
    cv::cvtColor(background(box_), b_, cv::COLOR_BGR2GRAY);
  }
  // The correlation over the window at image pixel (x, y) (clipped to the image), the
  // background's standard deviation there, and the number of pixels they were taken over.
  void at(int x, int y, double& ncc, double& background_std, int& count) {
    x -= box_.x;
    y -= box_.y;
    if (y == y_ && x == x_ + 1) {
      if (x - r_ - 1 >= 0) sums_.add(column(x - r_ - 1, y), -1);
      if (x + r_ < a_.cols) sums_.add(column(x + r_, y), 1);
    } else {
      sums_ = GreySums();
      for (int u = std::max(0, x - r_); u <= std::min(a_.cols - 1, x + r_); ++u)
        sums_.add(column(u, y), 1);
    }
    x_ = x;
    y_ = y;
    const GreySums& s = sums_;
    count = static_cast<int>(s.n);
    if (s.n < kMinTexturePixels) {
      ncc = background_std = 0.0;
      return;
    }
    const double n = static_cast<double>(s.n);
    const double va = s.saa - s.sa * static_cast<double>(s.sa) / n;
    const double vb = s.sbb - s.sb * static_cast<double>(s.sb) / n;
    const double cab = s.sab - s.sa * static_cast<double>(s.sb) / n;
    background_std = std::sqrt(std::max(0.0, vb) / n);
    ncc = va > 0 && vb > 0 ? cab / std::sqrt(va * vb) : 0.0;
  }

 private:
  // The sums over column u of the window's rows at row y.
  GreySums column(int u, int y) const {
    GreySums s;
    for (int v = std::max(0, y - r_); v <= std::min(a_.rows - 1, y + r_); ++v) {
      if (kind_.ptr<uchar>(v)[u] != kShadowByColour) continue;
      const int i = a_.ptr<uchar>(v)[u], j = b_.ptr<uchar>(v)[u];
      s.n += 1;
      s.sa += i;
      s.sb += j;
      s.saa += i * i;
      s.sbb += j * j;
      s.sab += i * j;
    }
    return s;
  }

  cv::Rect box_;
  cv::Mat a_, b_, kind_;  // over box_
  int r_;
  int x_ = -2, y_ = -2;  // the pixel last asked, whose window `sums_` holds
  GreySums sums_;
};

// The colour tests on one pixel and its background. Divisions are multiplied out: a ratio test
// `p / q <= r` becomes `p <= r * q` with q > 0, exact in integers where it can be.
struct ColourTest {
  explicit ColourTest(const ForegroundOptions& o)
      : chroma2(o.shadow_max_chroma * o.shadow_max_chroma),
        min_brightness(o.shadow_min_brightness),
        max_brightness(o.shadow_max_brightness) {}

  // Whether the pixel's normalised rgb lies within the shadow's chromaticity of the background's
  // (false where either is black: no chromaticity to compare).
  bool sameChroma(const cv::Vec3b& in, const cv::Vec3b& bg) const {
    const int is = in[0] + in[1] + in[2], bs = bg[0] + bg[1] + bg[2];
    if (is <= 0 || bs <= 0) return false;
    // The difference of normalised rgb, squared, times (is * bs)^2.
    std::int64_t c2 = 0;
    for (int k = 0; k < 3; ++k) {
      const std::int64_t c = std::int64_t{in[k]} * bs - std::int64_t{bg[k]} * is;
      c2 += c * c;
    }
    const double scale = static_cast<double>(is) * bs;
    return static_cast<double>(c2) <= chroma2 * scale * scale;
  }
  // A pixel over the threshold: a shadow when the background, dimmed by a bounded ratio (the scale
  // that best maps it onto the pixel, ib / bb), keeps its chromaticity.
  bool shadow(const cv::Vec3b& in, const cv::Vec3b& bg) const {
    int ib = 0, bb = 0;
    for (int k = 0; k < 3; ++k) {
      ib += in[k] * bg[k];
      bb += bg[k] * bg[k];
    }
    return bb > 0 && ib >= min_brightness * bb && ib <= max_brightness * bb && sameChroma(in, bg);
  }
  // A weak pixel is the person's only by a change of colour: one that keeps the background's
  // chromaticity is the background dimmed or brightened (a shadow's faint edge, the exposure's
  // drift). One without chromaticity (either black) is not.
  bool changesColour(const cv::Vec3b& in, const cv::Vec3b& bg) const {
    const int is = in[0] + in[1] + in[2], bs = bg[0] + bg[1] + bg[2];
    return is > 0 && bs > 0 && !sameChroma(in, bg);
  }

  double chroma2, min_brightness, max_brightness;
};

// `fg` extended by the weak pixels (`kind` kWeakByDistance) that change colour and reach one of
// `seeds` (its pixels) through such pixels, 8-connected: a flood from the strong pixels, so its
// cost follows the person's size, and the colour test runs only on the weak pixels it reaches, not
// on every speck of noise over the weak threshold.
void keepTouching(cv::Mat& fg, cv::Mat& kind, const cv::Mat& image, const cv::Mat& background,
                  const ColourTest& test, std::vector<cv::Point>& seeds) {
  const int w = fg.cols, h = fg.rows;
  while (!seeds.empty()) {
    const cv::Point p = seeds.back();
    seeds.pop_back();
    for (int y = std::max(0, p.y - 1); y <= std::min(h - 1, p.y + 1); ++y) {
      uchar* k = kind.ptr<uchar>(y);
      for (int x = std::max(0, p.x - 1); x <= std::min(w - 1, p.x + 1); ++x) {
        if (k[x] != kWeakByDistance) continue;
        const bool person =
            test.changesColour(image.ptr<cv::Vec3b>(y)[x], background.ptr<cv::Vec3b>(y)[x]);
        k[x] = person ? kWeak : kBackground;
        if (!person) continue;
        fg.ptr<uchar>(y)[x] = 255;
        seeds.emplace_back(x, y);
      }
    }
  }
}

// The distance test's verdict (kBackground, kWeakByDistance or kOverThreshold) for the first
// pixels of a row of BGR pixels, in vector registers; returns how many it did (the rest are left
// to the caller). The squared distance saturates at 65535, so thresholds from there on are left
// to the caller too.
int distanceLevels(const uchar* in, const uchar* bg, int width, int weak2, int t2, uchar* out) {
#if CV_SIMD
  if (t2 >= 65535) return 0;
  const int lanes = cv::v_uint8::nlanes;
  const cv::v_uint16 weak = cv::vx_setall_u16(static_cast<ushort>(weak2));
  const cv::v_uint16 over = cv::vx_setall_u16(static_cast<ushort>(t2));
  const cv::v_uint16 one = cv::vx_setall_u16(1);
  int x = 0;
  for (; x + lanes <= width; x += lanes) {
    cv::v_uint8 i0, i1, i2, b0, b1, b2;
    cv::v_load_deinterleave(in + 3 * x, i0, i1, i2);
    cv::v_load_deinterleave(bg + 3 * x, b0, b1, b2);
    cv::v_uint16 lo[3], hi[3];
    cv::v_expand(cv::v_absdiff(i0, b0), lo[0], hi[0]);
    cv::v_expand(cv::v_absdiff(i1, b1), lo[1], hi[1]);
    cv::v_expand(cv::v_absdiff(i2, b2), lo[2], hi[2]);
    cv::v_uint16 d_lo = cv::v_mul_wrap(lo[0], lo[0]), d_hi = cv::v_mul_wrap(hi[0], hi[0]);
    for (int k = 1; k < 3; ++k) {  // saturating sums
      d_lo = d_lo + cv::v_mul_wrap(lo[k], lo[k]);
      d_hi = d_hi + cv::v_mul_wrap(hi[k], hi[k]);
    }
    const cv::v_uint16 level_lo = ((d_lo > weak) & one) + ((d_lo > over) & one);
    const cv::v_uint16 level_hi = ((d_hi > weak) & one) + ((d_hi > over) & one);
    cv::v_store(out + x, cv::v_pack(level_lo, level_hi));
  }
  return x;
#else
  (void)in, (void)bg, (void)width, (void)weak2, (void)t2, (void)out;
  return 0;
#endif
}

}  // namespace

cv::Mat subtractBackground(const cv::Mat& image, const cv::Mat& background,
                           const ForegroundOptions& o, cv::Mat* shadows, cv::Mat* doubted) {
  if (image.type() != CV_8UC3 || background.type() != CV_8UC3 || image.size() != background.size())
    throw Error(
        "background subtraction: the frame and its background must be 8-bit colour images of one "
        "size");
  // The distance test first, on every pixel without a branch; the pixels over the threshold are
  // few, and only they are tested further here.
  const int t2 = static_cast<int>(std::floor(o.threshold * o.threshold));
  const bool hysteresis = o.hysteresis();
  const int weak2 =
      hysteresis ? static_cast<int>(std::floor(o.weak_threshold * o.weak_threshold)) : t2;
  cv::Mat kind(image.size(), CV_8UC1);
  std::vector<cv::Point> strong;
  for (int y = 0; y < image.rows; ++y) {
    const uchar* in = image.ptr<uchar>(y);
    const uchar* bg = background.ptr<uchar>(y);
    uchar* out = kind.ptr<uchar>(y);
    const int done = distanceLevels(in, bg, image.cols, weak2, t2, out);
    for (int x = done; x < image.cols; ++x) {
      int d2 = 0;
      for (int k = 0; k < 3; ++k) {
        const int d = in[3 * x + k] - bg[3 * x + k];
        d2 += d * d;
      }
      out[x] = static_cast<uchar>((d2 > weak2) + (d2 > t2));
    }
    // The few over the threshold found by memchr, which scans many bytes at a time.
    for (const uchar* p = out;
         (p = static_cast<const uchar*>(std::memchr(p, kOverThreshold, out + image.cols - p))); ++p)
      strong.emplace_back(static_cast<int>(p - out), y);
  }
  // Then a shadow's brightness ratio and chromaticity on the pixels over the threshold.
  const ColourTest test(o);
  cv::Point lo(image.cols, image.rows), hi(-1, -1);  // the shadows' box
  if (o.suppress_shadows)
    for (const cv::Point& p : strong) {
      const bool shadow = test.shadow(image.at<cv::Vec3b>(p), background.at<cv::Vec3b>(p));
      kind.at<uchar>(p) = shadow ? kShadowByColour : kPerson;
      if (!shadow) continue;
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
  // Then the texture test on the shadows by colour.
  std::unique_ptr<WindowCorrelation> texture;
  if (o.shadow_texture && hi.x >= 0)
    texture = std::make_unique<WindowCorrelation>(
        image, background, kind, cv::Rect(lo, hi + cv::Point(1, 1)), o.shadow_window_px);
  cv::Mat fg(image.size(), CV_8UC1, cv::Scalar(0));
  if (shadows) shadows->create(image.size(), CV_8UC1), shadows->setTo(0);
  if (doubted) doubted->create(image.size(), CV_8UC1), doubted->setTo(0);
  std::vector<cv::Point> seeds;
  for (const cv::Point& p : strong) {
    bool shadow = kind.at<uchar>(p) == kShadowByColour, confirmed = false;
    if (shadow && texture) {
      double ncc = 0, contrast = 0;
      int count = 0;
      texture->at(p.x, p.y, ncc, contrast, count);
      // A correlation of n pixels whose frame and background are unrelated lies within about
      // 1 / sqrt(n - 1) of 0; over a few pixels (a shadow's edge, a limb's folds) a high one is
      // often chance, the more so in smoothed (compressed) frames.
      confirmed = contrast >= o.shadow_min_contrast && ncc >= o.shadow_min_ncc &&
                  ncc * std::sqrt(count - 1.0) >= o.shadow_min_significance;
      shadow = contrast < o.shadow_min_contrast || confirmed;
    }
    if (shadow && !confirmed && doubted) doubted->at<uchar>(p) = 255;
    if (shadow) {
      if (shadows) shadows->at<uchar>(p) = 255;
    } else {
      fg.at<uchar>(p) = 255;
      seeds.push_back(p);
    }
  }
  // Not opened first: the rim of weak pixels round the person (its edge's blend with the
  // background) is what a thin limb needs most (docs/method.md).
  if (hysteresis) keepTouching(fg, kind, image, background, test, seeds);
  return fg;
}

void dropColourOnlyOutline(cv::Mat& mask, const cv::Mat& image, const cv::Mat& background,
                           double level, const cv::Mat& skip) {
  if (mask.empty()) return;
  if (image.type() != CV_8UC3 || background.type() != CV_8UC3 || image.size() != mask.size() ||
      background.size() != mask.size() || (!skip.empty() && skip.size() != mask.size()))
    throw Error(
        "outline refinement: the mask, frame and background must be of one size, the "
        "frame and background 8-bit colour");
  // The squared grey-axis component of a difference (dB, dG, dR) is (dB + dG + dR)^2 / 3.
  const double level2 = 3.0 * level * level;
  cv::Mat inner;
  cv::erode(mask, inner, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  for (int y = 0; y < mask.rows; ++y) {
    uchar* m = mask.ptr<uchar>(y);
    const uchar* in = inner.ptr<uchar>(y);
    const uchar* sk = skip.empty() ? nullptr : skip.ptr<uchar>(y);
    const uchar* a = image.ptr<uchar>(y);
    const uchar* b = background.ptr<uchar>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (!m[x] || in[x] || (sk && sk[x])) continue;
      const int grey =
          (a[3 * x] - b[3 * x]) + (a[3 * x + 1] - b[3 * x + 1]) + (a[3 * x + 2] - b[3 * x + 2]);
      if (grey * grey <= level2) m[x] = 0;
    }
  }
}

}  // namespace voxcap

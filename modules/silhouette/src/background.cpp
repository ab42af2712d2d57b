#include "voxcap/silhouette/background.h"

#include <algorithm>
#include <cmath>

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

cv::Mat subtractBackground(const cv::Mat& image, const cv::Mat& background,
                           const ForegroundOptions& o, cv::Mat* shadows) {
  if (image.type() != CV_8UC3 || background.type() != CV_8UC3 || image.size() != background.size())
    throw Error(
        "background subtraction: the frame and its background must be 8-bit colour images of one "
        "size");
  cv::Mat fg(image.size(), CV_8UC1, cv::Scalar(0));
  if (shadows) shadows->create(image.size(), CV_8UC1), shadows->setTo(0);
  const double t2 = o.threshold * o.threshold;
  for (int y = 0; y < image.rows; ++y) {
    const cv::Vec3b* in = image.ptr<cv::Vec3b>(y);
    const cv::Vec3b* bg = background.ptr<cv::Vec3b>(y);
    uchar* out = fg.ptr<uchar>(y);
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
      if (d2 <= t2) continue;
      if (o.suppress_shadows && bb > 0 && is > 0) {
        const double brightness =
            ib / bb;  // the scale that best maps the background onto the pixel
        double chroma2 = 0;
        for (int k = 0; k < 3; ++k) {
          const double c = in[x][k] / is - bg[x][k] / bs;
          chroma2 += c * c;
        }
        if (brightness >= o.shadow_min_brightness && brightness <= o.shadow_max_brightness &&
            chroma2 <= o.shadow_max_chroma * o.shadow_max_chroma) {
          if (shadows) shadows->at<uchar>(y, x) = 255;
          continue;
        }
      }
      out[x] = 255;
    }
  }
  return fg;
}

}  // namespace voxcap

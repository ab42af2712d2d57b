#include "voxcap/plot/line_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"

namespace voxcap {

double niceTickStep(double range, int target) {
  if (!(range > 0)) return 1.0;
  const double raw = range / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

LinePlot::LinePlot(std::string title, std::string x_label, std::string y_label)
    : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

void LinePlot::addLine(const std::vector<double>& x, const std::vector<double>& y,
                       const cv::Scalar& bgr, const std::string& label) {
  lines_.push_back({x, y, bgr, label});
}

void LinePlot::addBars(const std::vector<double>& values, const std::vector<std::string>& names,
                       const cv::Scalar& bgr) {
  bars_ = values;
  bar_names_ = names;
  bar_colour_ = bgr;
}

void LinePlot::addHorizontal(double y, const cv::Scalar& bgr, const std::string& label) {
  hlines_.push_back({y, bgr, label});
}

namespace {
std::string fmt(double v) {
  char buf[32];
  if (std::fabs(v) >= 100 || v == std::floor(v))
    std::snprintf(buf, sizeof(buf), "%.0f", v);
  else
    std::snprintf(buf, sizeof(buf), "%.2g", v);
  return buf;
}
}  // namespace

cv::Mat LinePlot::render(int width, int height) const {
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 70, right = 20, top = 40, bottom = bars_.empty() ? 55 : 90;
  const cv::Rect area(left, top, width - left - right, height - top - bottom);
  const int font = cv::FONT_HERSHEY_SIMPLEX;

  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = 0, ymax = -xmin;
  auto finite = [](double v) { return std::isfinite(v); };
  for (const Series& s : lines_)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!finite(s.x[i]) || !finite(s.y[i])) continue;
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, s.y[i]);
      ymax = std::max(ymax, s.y[i]);
    }
  if (!bars_.empty()) {
    xmin = -0.5;
    xmax = bars_.size() - 0.5;
    for (double v : bars_)
      if (finite(v)) ymax = std::max(ymax, v);
  }
  for (const HLine& h : hlines_) ymax = std::max(ymax, h.y);
  if (!finite(xmin) || !finite(xmax)) xmin = 0, xmax = 1;
  if (xmax <= xmin) xmax = xmin + 1;
  if (!finite(ymax) || ymax <= ymin) ymax = ymin + 1;
  ymax *= 1.08;

  auto px = [&](double x) {
    return area.x + static_cast<int>((x - xmin) / (xmax - xmin) * area.width);
  };
  auto py = [&](double y) {
    return area.y + area.height - static_cast<int>((y - ymin) / (ymax - ymin) * area.height);
  };

  // Grid and ticks.
  const double ystep = niceTickStep(ymax - ymin);
  for (double y = std::ceil(ymin / ystep) * ystep; y <= ymax; y += ystep) {
    cv::line(img, {area.x, py(y)}, {area.x + area.width, py(y)}, cv::Scalar(225, 225, 225), 1);
    cv::putText(img, fmt(y), {5, py(y) + 4}, font, 0.4, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  if (bars_.empty()) {
    const double xstep = niceTickStep(xmax - xmin);
    for (double x = std::ceil(xmin / xstep) * xstep; x <= xmax; x += xstep) {
      cv::line(img, {px(x), area.y + area.height}, {px(x), area.y + area.height + 4},
               cv::Scalar(0, 0, 0), 1);
      cv::putText(img, fmt(x), {px(x) - 10, area.y + area.height + 18}, font, 0.4,
                  cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
    }
  }
  cv::rectangle(img, area, cv::Scalar(0, 0, 0), 1);

  // Bars.
  for (size_t i = 0; i < bars_.size(); ++i) {
    if (!finite(bars_[i])) continue;
    const int x0 = px(i - 0.35), x1 = px(i + 0.35);
    cv::rectangle(img, cv::Point(x0, py(bars_[i])), cv::Point(x1, py(0)), bar_colour_, cv::FILLED);
    if (i < bar_names_.size()) {
      cv::putText(img, bar_names_[i],
                  {x0 - 4, area.y + area.height + 16 + 14 * static_cast<int>(i % 3)}, font, 0.35,
                  cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    }
  }
  // Lines.
  int legend_y = area.y + 16;
  for (const Series& s : lines_) {
    std::vector<cv::Point> pts;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!finite(s.x[i]) || !finite(s.y[i])) {
        if (pts.size() > 1) cv::polylines(img, pts, false, s.colour, 1, cv::LINE_AA);
        pts.clear();
        continue;
      }
      pts.emplace_back(px(s.x[i]), py(s.y[i]));
    }
    if (pts.size() > 1)
      cv::polylines(img, pts, false, s.colour, 1, cv::LINE_AA);
    else if (pts.size() == 1)
      cv::circle(img, pts[0], 2, s.colour, cv::FILLED);
    if (!s.label.empty()) {
      cv::line(img, {area.x + area.width - 190, legend_y - 4},
               {area.x + area.width - 165, legend_y - 4}, s.colour, 2);
      cv::putText(img, s.label, {area.x + area.width - 160, legend_y}, font, 0.45,
                  cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      legend_y += 18;
    }
  }
  for (const HLine& h : hlines_) {
    cv::line(img, {area.x, py(h.y)}, {area.x + area.width, py(h.y)}, h.colour, 1, cv::LINE_AA);
    cv::putText(img, h.label, {area.x + 6, py(h.y) - 4}, font, 0.4, h.colour, 1, cv::LINE_AA);
  }
  // Titles.
  cv::putText(img, title_, {left + 110, 22}, font, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, x_label_, {area.x + area.width / 2 - 40, height - 12}, font, 0.5,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, y_label_, {5, top - 8}, font, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return img;
}

void LinePlot::savePng(const std::string& path, int width, int height) const {
  AtomicFile file(path);
  if (!cv::imwrite(file.tempPath(), render(width, height)))
    throw fileError(path, "cannot be written");
  file.commit();
}

}  // namespace voxcap

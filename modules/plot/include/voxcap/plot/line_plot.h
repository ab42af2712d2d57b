#pragma once
// A small line/bar plot rendered with OpenCV into a PNG: axes with ticks, labelled series,
// reference lines. Enough for the paper-style figures (error over frames, per-joint errors, ms per
// stage).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace voxcap {

class LinePlot {
 public:
  LinePlot(std::string title, std::string x_label, std::string y_label);

  void addLine(const std::vector<double>& x, const std::vector<double>& y, const cv::Scalar& bgr,
               const std::string& label);
  // Bars at x = 0..n-1 with a text label under each.
  void addBars(const std::vector<double>& values, const std::vector<std::string>& names,
               const cv::Scalar& bgr);
  void addHorizontal(double y, const cv::Scalar& bgr, const std::string& label);

  cv::Mat render(int width = 900, int height = 480) const;
  // Atomic PNG write; throws voxcap::Error on failure.
  void savePng(const std::string& path, int width = 900, int height = 480) const;

 private:
  struct Series {
    std::vector<double> x, y;
    cv::Scalar colour;
    std::string label;
  };
  struct HLine {
    double y;
    cv::Scalar colour;
    std::string label;
  };
  std::string title_, x_label_, y_label_;
  std::vector<Series> lines_;
  std::vector<double> bars_;
  std::vector<std::string> bar_names_;
  cv::Scalar bar_colour_;
  std::vector<HLine> hlines_;
};

// Round tick step (1, 2, 5 x 10^k) giving about `target` ticks over `range`.
double niceTickStep(double range, int target = 6);

}  // namespace voxcap

#include "voxcap/report/stage_plot.h"

#include "voxcap/plot/line_plot.h"

namespace voxcap {
namespace {

class StagePlotSink : public RunSink {
 public:
  std::string file() const override { return "stage_ms.png"; }
  void write(const std::string& path, const RunSummary& summary) const override {
    LinePlot plot("Milliseconds per frame per stage (mean)", "stage", "ms per frame");
    std::vector<double> ms;
    std::vector<std::string> names;
    for (const StageStats& st : summary.stages) ms.push_back(st.meanMs()), names.push_back(st.type);
    plot.addBars(ms, names, cv::Scalar(180, 110, 40));
    plot.savePng(path);
  }
};

}  // namespace

std::shared_ptr<const RunSink> stagePlotSink() { return std::make_shared<StagePlotSink>(); }

}  // namespace voxcap

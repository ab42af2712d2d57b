#pragma once
// <out>/report.html: one page a person opens in a browser after a run: the settings, the per-stage
// timing table and plot, a 3D view of the skeleton and voxels over time, the Eq. (7) figures when
// the dataset has ground truth, and a few overlay frames. Figures are linked by relative paths, so
// the output folder can be moved or shared whole. On load, the page records how many figures loaded
// in <body data-figures-loaded=N data-figures=M>, which the tests read through headless Chromium.

#include <optional>
#include <string>
#include <vector>

#include "voxcap/eval/pose_error.h"
#include "voxcap/pipeline/runner.h"

namespace voxcap {

struct ReportInputs {
  std::string out_dir;
  std::string pipeline_file;
  std::string pipeline_text;  // the YAML as run (with overrides listed separately)
  std::vector<std::string> overrides;
  std::string dataset_dir;
  int cameras = 0;
  const RunSummary* summary = nullptr;
  std::optional<EvalResult> eval;           // with eval/ plots written next to it
  std::vector<std::string> overlay_images;  // paths relative to out_dir
  bool viewer = false;       // <out>/viewer/ is written (viewer_page.h): the page shows it
  std::string viewer_error;  // else why not, said on the page
};

std::string runReportHtml(const ReportInputs& in);
// Writes <out>/report.html atomically and returns its path.
std::string writeRunReport(const ReportInputs& in);

}  // namespace voxcap

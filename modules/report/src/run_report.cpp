#include "voxcap/report/run_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "voxcap/io/atomic_file.h"
#include "voxcap/report/html_text.h"
#include "voxcap/report/viewer_page.h"

namespace fs = std::filesystem;

namespace voxcap {
namespace {

std::string number(double v, const char* fmt = "%.1f") {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

std::string figure(const std::string& src, const std::string& caption) {
  return "<figure><img src=\"" + htmlEscape(src) + "\" alt=\"" + htmlEscape(caption) +
         "\"><figcaption>" + htmlEscape(caption) + "</figcaption></figure>\n";
}

std::string row(const std::vector<std::string>& cells, const char* tag = "td") {
  std::string out = "<tr>";
  for (const std::string& c : cells) out += std::string("<") + tag + ">" + c + "</" + tag + ">";
  return out + "</tr>\n";
}

}  // namespace

std::string runReportHtml(const ReportInputs& in) {
  const RunSummary& s = *in.summary;
  std::string h = R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>voxcap run report</title>
<style>
body { font-family: sans-serif; margin: 2em; max-width: 1100px; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; }
td, th { border: 1px solid #ccc; padding: 3px 8px; text-align: right; }
td:first-child, th:first-child { text-align: left; }
figure { display: inline-block; margin: 0.5em; } figure img { max-width: 520px; border: 1px solid #ddd; }
#voxcap-viewer canvas { border: 1px solid #ddd; display: block; }
.viewer-controls { margin: 0.4em 0; } .viewer-controls > * { margin-right: 0.6em; vertical-align: middle; }
#viewer-frame { width: 40%; } #viewer-error { width: 100%; height: 48px; cursor: pointer; }
pre { background: #f4f4f4; padding: 0.8em; overflow-x: auto; }
</style></head>
<body data-figures-loaded="0">
<h1>voxcap run report</h1>
)";
  h += "<h2>3D view</h2>\n";
  h += in.viewer ? viewerHtml() : "<p>No 3D view: " + htmlEscape(in.viewer_error) + ".</p>\n";
  h += "<h2>Settings</h2>\n<table>\n";
  h += row({"dataset", htmlEscape(in.dataset_dir)});
  h += row({"cameras", std::to_string(in.cameras)});
  h += row({"pipeline", htmlEscape(in.pipeline_file)});
  std::string overrides;
  for (const std::string& o : in.overrides) overrides += htmlEscape(o) + " ";
  h += row({"overrides", overrides.empty() ? "none" : overrides});
  h += row({"frames", std::to_string(s.frames_total) + " (" + std::to_string(s.frames_ok) +
                          " ok, " + std::to_string(s.frames_failed) + " failed, " +
                          std::to_string(s.camera_frames_missing) + " camera frames missing)"});
  h += row({"end to end",
            number(s.fps) + " frames per second (" + number(s.wall_seconds, "%.2f") + " s)"});
  h += "</table>\n<pre>" + htmlEscape(in.pipeline_text) + "</pre>\n";

  h += "<h2>Timing</h2>\n<table>\n" + row({"stage", "mean ms", "max ms", "frames", "failed"}, "th");
  for (const StageStats& st : s.stages)
    h += row({htmlEscape(st.type), number(st.meanMs(), "%.2f"), number(st.max_ms, "%.2f"),
              std::to_string(st.frames_processed), std::to_string(st.frames_failed)});
  h += "</table>\n";
  for (const std::string& p : s.outputs)
    if (fs::path(p).extension() == ".png")  // a sink's picture (stage_ms.png: the stage times)
      h += figure(fs::path(p).filename().string(), fs::path(p).filename() == "stage_ms.png"
                                                       ? "mean milliseconds per frame per stage"
                                                       : fs::path(p).stem().string());

  h += "<h2>Accuracy</h2>\n";
  if (in.eval && in.eval->frames_evaluated > 0) {
    const EvalResult& e = *in.eval;
    h +=
        "<p>Eq. (7), mean Euclidean joint error against the dataset's ground truth.</p>\n<table>\n";
    h += row({"mean", number(e.mean_mm) + " mm"}) + row({"median", number(e.median_mm) + " mm"}) +
         row({"p95", number(e.p95_mm) + " mm"}) + row({"max", number(e.max_mm) + " mm"}) +
         row({"frames evaluated", std::to_string(e.frames_evaluated)}) +
         row({"frames missing", std::to_string(e.frames_missing)});
    h += "</table>\n<table>\n" + row({"joint", "mean mm"}, "th");
    for (int j = 0; j < kNumJoints; ++j)
      h += row({jointName(static_cast<Joint>(j)), number(e.joint_mean_mm[j])});
    h += "</table>\n";
    h += figure("eval/error_over_frames.png", "error over frames (Eq. 7)");
    h += figure("eval/per_joint.png", "mean error per joint");
  } else if (in.eval) {
    h += "<p>The dataset has ground truth, but no frame had a pose to compare.</p>\n";
  } else {
    h += "<p>The dataset has no ground truth (joints.csv): no error figures.</p>\n";
  }

  h += "<h2>Overlays</h2>\n";
  if (in.overlay_images.empty()) h += "<p>No frame with a pose.</p>\n";
  for (const std::string& img : in.overlay_images) h += figure(img, img);

  h += "<h2>Outputs</h2>\n<ul>\n";
  for (const std::string& p : {s.joints_csv, s.run_json})
    if (!p.empty())
      h += "<li><a href=\"" + htmlEscape(fs::path(p).filename().string()) + "\">" +
           htmlEscape(fs::path(p).filename().string()) + "</a></li>\n";
  for (const std::string& p : s.outputs)
    h += "<li><a href=\"" + htmlEscape(fs::path(p).filename().string()) + "\">" +
         htmlEscape(fs::path(p).filename().string()) + "</a></li>\n";
  h += "</ul>\n";
  h += R"(<script>
window.addEventListener('load', function () {
  var imgs = document.querySelectorAll('figure img'), ok = 0;
  imgs.forEach(function (i) { if (i.complete && i.naturalWidth > 0) ok++; });
  document.body.setAttribute('data-figures', imgs.length);
  document.body.setAttribute('data-figures-loaded', ok);
});
</script>
</body></html>
)";
  return h;
}

std::string writeRunReport(const ReportInputs& in) {
  const std::string path = (fs::path(in.out_dir) / "report.html").string();
  writeTextFile(path, runReportHtml(in));
  return path;
}

}  // namespace voxcap

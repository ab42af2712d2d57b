#include "voxcap/batch/batch_summary.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "voxcap/io/atomic_file.h"
#include "voxcap/report/html_text.h"

namespace fs = std::filesystem;

namespace voxcap {
namespace {

std::string csvCell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return out + "\"";
}

std::string fixed(double v, const char* fmt) {
  if (v < 0 || !std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

}  // namespace

BatchSummary summariseBatch(const Manifest& manifest, const std::string& out_dir) {
  BatchSummary s;
  for (const Take& t : manifest.takes) {
    s.records.push_back(readTakeRecord(out_dir, t));
    const std::string& state = s.records.back().state;
    state == "ok" ? ++s.ok : state == "failed" ? ++s.failed : ++s.unfinished;
  }
  return s;
}

BatchSummary writeBatchSummary(const Manifest& manifest, const std::string& out_dir) {
  const BatchSummary s = summariseBatch(manifest, out_dir);
  std::string csv =
      "take,state,exit_code,frames,posed,fps,mean_mm,median_mm,seconds,dataset,"
      "error,report\n";
  std::string rows;
  for (std::size_t i = 0; i < manifest.takes.size(); ++i) {
    const Take& t = manifest.takes[i];
    const TakeRecord& r = s.records[i];
    const std::string report = "takes/" + t.name + "/report.html";
    const bool has_report = fs::exists(fs::path(out_dir) / report);
    csv += csvCell(t.name) + "," + r.state + "," + std::to_string(r.exit_code) + "," +
           std::to_string(r.frames) + "," + std::to_string(r.posed) + "," + fixed(r.fps, "%.1f") +
           "," + fixed(r.mean_mm, "%.1f") + "," + fixed(r.median_mm, "%.1f") + "," +
           fixed(r.seconds, "%.1f") + "," + csvCell(t.dataset) + "," + csvCell(r.error) + "," +
           (has_report ? report : "") + "\n";
    rows += "<tr class=\"" + r.state + "\"><td>" + htmlEscape(t.name) + "</td><td>" + r.state +
            "</td><td>" + std::to_string(r.frames) + "</td><td>" + std::to_string(r.posed) +
            "</td><td>" + fixed(r.fps, "%.1f") + "</td><td>" + fixed(r.mean_mm, "%.1f") +
            "</td><td>" + fixed(r.median_mm, "%.1f") + "</td><td>" + fixed(r.seconds, "%.1f") +
            "</td><td>" + htmlEscape(t.dataset) + "</td><td>" + htmlEscape(r.error) + "</td><td>" +
            (has_report ? "<a href=\"" + htmlEscape(report) + "\">report</a>" : "") +
            "</td></tr>\n";
  }
  writeTextFile((fs::path(out_dir) / "batch.csv").string(), csv);
  const std::string page =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>voxcap batch</title>"
      "<style>body{font-family:sans-serif;margin:2em;color:#222}table{border-collapse:collapse}"
      "td,th{border:1px solid #ccc;padding:3px 8px}tr.failed td{background:#fde2e2}"
      "tr.running td,tr.pending td{background:#fff4d6}</style></head><body>\n"
      "<h1>voxcap batch</h1>\n<p>" +
      htmlEscape(manifest.path) + ": " + std::to_string(manifest.takes.size()) + " takes, " +
      std::to_string(s.ok) + " ok, " + std::to_string(s.failed) + " failed, " +
      std::to_string(s.unfinished) +
      " not finished.</p>\n<table>\n<tr><th>take</th><th>state</th><th>frames</th><th>with a "
      "pose</th><th>fps</th><th>mean mm</th><th>median mm</th><th>seconds</th><th>dataset</th>"
      "<th>error</th><th>report</th></tr>\n" +
      rows + "</table>\n</body></html>\n";
  writeTextFile((fs::path(out_dir) / "batch.html").string(), page);
  return s;
}

}  // namespace voxcap

#include "voxcap/report/finish_run.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "voxcap/report/run_report.h"
#include "voxcap/report/viewer_page.h"

namespace fs = std::filesystem;

namespace voxcap {

FinishedRun finishRun(const Dataset& dataset, const RunSummary& summary, const std::string& out_dir,
                      const FinishOptions& options) {
  FinishedRun done;
  const bool has_pose = !summary.joints_csv.empty();
  // The truth over the frames this run covered.
  std::vector<PoseRow> truth;
  if (has_pose && dataset.hasTruth()) {
    try {
      for (PoseRow& t : dataset.truth())
        if (!summary.poses.frames.empty() && t.frame >= summary.poses.frames.front().frame &&
            t.frame <= summary.poses.frames.back().frame)
          truth.push_back(std::move(t));
      std::vector<PoseRow> estimate;
      for (const PoseRecord& r : summary.poses.frames) estimate.push_back({r.frame, r.pose});
      done.eval = evaluatePoses(truth, estimate);
      done.eval_dir = (fs::path(out_dir) / "eval").string();
      writeEvalOutputs(*done.eval, done.eval_dir);
    } catch (const std::exception& e) {
      spdlog::warn("evaluation against {}/joints.csv skipped: {}", dataset.dir(), e.what());
      truth.clear();
      done.eval.reset();
      done.eval_dir.clear();
    }
  }
  ReportInputs in;
  if (has_pose) {
    try {
      ViewerInputs view;
      view.rig = &dataset.rig();
      view.poses = &summary.poses;
      view.truth = std::move(truth);
      view.eval = done.eval ? &*done.eval : nullptr;
      view.hulls = options.hulls;
      done.viewer_error = writeViewer(out_dir, view);
    } catch (const std::exception& e) {
      done.viewer_error = std::string("the 3D view could not be written: ") + e.what();
    }
    if (!done.viewer_error.empty()) spdlog::warn("report: {}", done.viewer_error);
  } else {
    done.viewer_error = "the pipeline gives no pose, so there is nothing to show in 3D";
  }
  in.viewer = done.viewer_error.empty();
  in.viewer_error = done.viewer_error;
  if (has_pose) {
    try {
      const std::vector<int> frames = options.all_overlays
                                          ? std::vector<int>{}
                                          : sampleFrames(summary.poses, options.report_frames);
      if (options.all_overlays || !frames.empty())
        done.overlays =
            writeOverlays(dataset, summary.poses, (fs::path(out_dir) / "overlays").string(), frames,
                          options.all_overlays);
      // The report shows the sampled frames, from every camera.
      const std::vector<int> shown = sampleFrames(summary.poses, options.report_frames);
      for (const std::string& png : done.overlays.pngs) {
        const fs::path p(png);
        for (int f : shown)
          if (p.filename() == frameFileName(f))
            in.overlay_images.push_back(fs::relative(p, out_dir).string());
      }
    } catch (const std::exception& e) {
      spdlog::warn("overlays skipped: {}", e.what());
    }
  }
  try {
    in.out_dir = out_dir;
    in.pipeline_file = options.pipeline_file;
    std::ifstream yaml(options.pipeline_file);
    std::stringstream text;
    text << yaml.rdbuf();
    in.pipeline_text = text.str();
    in.overrides = options.overrides;
    in.dataset_dir = dataset.dir();
    in.cameras = static_cast<int>(dataset.rig().cameras.size());
    in.summary = &summary;
    in.eval = done.eval;
    done.report = writeRunReport(in);
  } catch (const std::exception& e) {
    spdlog::warn("report.html not written: {}", e.what());
  }
  return done;
}

}  // namespace voxcap

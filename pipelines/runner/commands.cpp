#include "commands.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "builtin_stages.h"
#include "voxcap/core/error.h"
#include "voxcap/core/parallel.h"
#include "voxcap/eval/pose_error.h"
#include "voxcap/fitting/arm_prior.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/joint_map/joint_offsets.h"
#include "voxcap/smoothing/pose_smoother.h"
#include "voxcap/pipeline/runner.h"
#include "voxcap/silhouette/mask_score.h"
#include "voxcap/report/finish_run.h"
#include "voxcap/report/hull_recorder.h"
#include "voxcap/synth/generator.h"
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace voxcap::cli {
namespace {

std::vector<Override> parseOverrides(const std::vector<std::string>& args) {
  std::vector<Override> out;
  for (const std::string& a : args) {
    if (a.rfind("--", 0) != 0)
      throw Error("unexpected argument '" + a +
                  "' (overrides look like --<stage>.<option>=<value>)");
    out.push_back(parseOverride(a));
  }
  return out;
}

// `in` (a joints.csv) low-passed into `out`; the frames written.
std::size_t writeSmoothed(const std::string& in, const std::string& out, double fps,
                          const SmoothOptions& options) {
  const std::vector<PoseRow> rows = smoothPoses(readJointsCsv(in), fps, options);
  std::string text = jointsCsvHeader() + "\n";
  for (const PoseRow& r : rows) text += jointsCsvRow(r.frame, r.pose) + "\n";
  writeTextFile(out, text);
  return rows.size();
}

}  // namespace

int runCommand(const RunArgs& args) {
  Pipeline pipeline =
      Pipeline::load(args.pipeline, builtinStages(), parseOverrides(args.overrides));
  auto dataset = Dataset::open(args.dataset);
  RunOptions opt;
  opt.out_dir = args.out;
  opt.progress = !args.quiet;
  opt.resume = args.resume;
  opt.sinks = builtinSinks();
  if (!args.frames.empty()) parseFrameRange(args.frames, opt.first_frame, opt.end_frame);
  const double fps = dataset->rig().fps > 0 ? dataset->rig().fps : 60.0;
  if (args.smooth > 0) OnlinePoseSmoother(fps, args.smooth);  // a bad cut-off, before any frame
  if (args.threads < 0)
    throw Error("--threads must be 0 (one per core) or more, not " + std::to_string(args.threads));
  const ThreadLimit threads(args.threads);
  spdlog::info("pipeline {} on {} ({} cameras, {} frames, {} threads)", args.pipeline, args.dataset,
               dataset->rig().cameras.size(), dataset->frameCount(), threadsAllowed());
  // The voxels of the report's 3D view, thinned to its budget over the frames this run will give.
  HullRecorder hulls((opt.end_frame < 0 ? dataset->frameCount() : opt.end_frame) - opt.first_frame);
  opt.frame_observers.push_back(hulls.observer());
  const RunSummary s = runPipeline(pipeline, dataset, opt);
  std::printf("%d frames (%d ok, %d failed, %d camera frames missing) at %.1f fps end to end\n",
              s.frames_total, s.frames_ok, s.frames_failed, s.camera_frames_missing, s.fps);
  for (const StageStats& st : s.stages)
    std::printf("  %-22s %8.2f ms mean  %8.2f ms max  %d failed\n", st.type.c_str(), st.meanMs(),
                st.max_ms, st.frames_failed);
  if (!s.joints_csv.empty()) std::printf("poses:   %s\n", s.joints_csv.c_str());
  if (args.smooth > 0 && !s.joints_csv.empty()) {
    SmoothOptions o;
    o.cutoff_hz = args.smooth;
    o.online = args.smooth_online;
    const std::string path = (std::filesystem::path(args.out) / "joints_smooth.csv").string();
    writeSmoothed(s.joints_csv, path, fps, o);
    std::printf("smoothed: %s (%s, %.1f Hz)\n", path.c_str(), o.online ? "online" : "zero-phase",
                o.cutoff_hz);
  }
  for (const std::string& e : s.outputs) std::printf("output:  %s\n", e.c_str());
  std::printf("summary: %s\n", s.run_json.c_str());
  std::printf("dumps:   %s\n", (std::filesystem::path(args.out) / "dumps").string().c_str());
  FinishOptions finish;
  finish.pipeline_file = args.pipeline;
  finish.overrides = args.overrides;
  finish.all_overlays = args.overlays;
  finish.hulls = &hulls.hulls();
  const FinishedRun done = finishRun(*dataset, s, args.out, finish);
  if (done.eval)
    std::printf("eval:    %s (%s)\n", done.eval_dir.c_str(), evalSummaryText(*done.eval).c_str());
  if (!done.overlays.pngs.empty())
    std::printf("overlay: %s (%zu PNG)\n",
                (std::filesystem::path(args.out) / "overlays").string().c_str(),
                done.overlays.pngs.size());
  for (const std::string& v : done.overlays.videos) std::printf("video:   %s\n", v.c_str());
  if (!done.report.empty()) std::printf("report:  %s\n", done.report.c_str());
  return 0;
}

int stagesCommand() {
  for (const StageRegistry::Entry& e : builtinStages().entries()) {
    auto stage = builtinStages().create(e.type);
    std::string reads;
    for (const PayloadType t : stage->reads())
      reads += std::string(reads.empty() ? "; also reads the frame's " : ", ") + payloadTypeName(t);
    std::printf("%s  (%s -> %s%s)\n  %s\n", e.type.c_str(), payloadTypeName(stage->inputType()),
                payloadTypeName(stage->outputType()), reads.c_str(), e.description.c_str());
    for (const OptionInfo& o : stage->options().list())
      std::printf("    %-20s %-8s default %-10s %s\n", o.name.c_str(), o.type.c_str(),
                  o.default_value.c_str(), o.help.c_str());
    std::printf("    %-20s %-8s default %-10s %s\n\n", "dump", "bool", "false",
                "write this stage's output under <out>/dumps/<stage>/");
  }
  std::printf("run sinks (written in <out> once the frames are done):");
  for (const auto& sink : builtinSinks()) std::printf(" %s", sink->file().c_str());
  std::printf("\n");
  return 0;
}

int validateCommand(const std::string& path, const std::vector<std::string>& overrides) {
  Pipeline pipeline = Pipeline::load(path, builtinStages(), parseOverrides(overrides));
  std::printf("%s: valid, %zu stages, gives a %s\n%s", path.c_str(), pipeline.steps().size(),
              payloadTypeName(pipeline.outputType()), pipeline.describe().c_str());
  return 0;
}

int smoothCommand(const SmoothArgs& args) {
  SmoothOptions o;
  o.cutoff_hz = args.cutoff;
  o.online = args.online;
  const std::size_t n = writeSmoothed(args.in, args.out, args.fps, o);
  std::printf("wrote %s: %zu frames, %s low-pass at %.1f Hz\n", args.out.c_str(), n,
              args.online ? "online (causal)" : "zero-phase", args.cutoff);
  return 0;
}

namespace {

// Mean Eq. (7) error over the pairs, before and after `move`: a fit's own figure, not a test.
template <typename Move>
std::pair<double, double> errorBeforeAfter(const std::vector<PosePair>& pairs, Move move) {
  double before = 0, after = 0;
  int n = 0;
  for (const PosePair& p : pairs) {
    const double e = poseErrorMm(p.truth, p.estimate);
    if (std::isnan(e)) continue;  // no joint in both
    before += e;
    after += poseErrorMm(p.truth, move(p.estimate));
    ++n;
  }
  return {before / std::max(n, 1), after / std::max(n, 1)};
}

// Leave one group out: each file scored (Eq. (7), mean over its frames) before and with a
// regressor learned on the other groups' files. `file_pairs[i]`: the pairs of file i.
void crossValidate(const OffsetsArgs& args, const std::vector<std::vector<PosePair>>& file_pairs,
                   const std::vector<Joint>& moved) {
  std::vector<std::string> labels = args.groups;
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  for (const std::string& label : labels) {
    std::vector<PosePair> others;
    for (std::size_t i = 0; i < file_pairs.size(); ++i)
      if (args.groups[i] != label)
        others.insert(others.end(), file_pairs[i].begin(), file_pairs[i].end());
    const JointRegressor regressor = fitJointRegressor(others, args.ridge, moved);
    for (std::size_t i = 0; i < file_pairs.size(); ++i) {
      if (args.groups[i] != label) continue;
      const auto [before, after] = errorBeforeAfter(
          file_pairs[i], [&](const Skeleton& pose) { return regressor.apply(pose); });
      std::printf("left out %s: %s: %zu frames, %.2f -> %.2f mm\n", label.c_str(),
                  args.estimate[i].c_str(), file_pairs[i].size(), before, after);
    }
  }
}

int regressorCommand(const OffsetsArgs& args, const std::vector<PosePair>& pairs,
                     const std::vector<std::vector<PosePair>>& file_pairs) {
  if (!(args.ridge >= 0)) throw Error("offsets: --ridge must be 0 or more");
  std::vector<Joint> moved;
  for (const std::string& name : args.joints) {
    const auto j = jointFromName(name);
    if (!j) {
      std::string valid;
      for (int k = 0; k < kNumJoints; ++k)
        valid += std::string(k ? ", " : "") + jointName(static_cast<Joint>(k));
      throw Error("offsets: --joints: no joint '" + name + "' (valid: " + valid + ")");
    }
    moved.push_back(*j);
  }
  if (!args.groups.empty()) {
    if (args.groups.size() != args.truth.size())
      throw Error("offsets: " + std::to_string(args.groups.size()) + " --groups against " +
                  std::to_string(args.truth.size()) + " --truth files (one label each)");
    crossValidate(args, file_pairs, moved);
  }
  const JointRegressor regressor = fitJointRegressor(pairs, args.ridge, moved);
  const auto [before, after] =
      errorBeforeAfter(pairs, [&](const Skeleton& pose) { return regressor.apply(pose); });
  std::fprintf(stderr,
               "offsets: regressor from %zu frames of %zu files; mean joint error on them %.1f -> "
               "%.1f mm\n",
               pairs.size(), args.truth.size(), before, after);
  regressor.write(args.regressor);
  return 0;
}

}  // namespace

int offsetsCommand(const OffsetsArgs& args) {
  if (args.truth.size() != args.estimate.size())
    throw Error("offsets: " + std::to_string(args.truth.size()) + " --truth files against " +
                std::to_string(args.estimate.size()) + " --estimate files (they pair in order)");
  std::vector<PosePair> pairs;
  std::vector<std::vector<PosePair>> file_pairs(args.truth.size());
  for (std::size_t i = 0; i < args.truth.size(); ++i) {
    pairByFrame(readJointsCsv(args.estimate[i]), readJointsCsv(args.truth[i]), file_pairs[i]);
    pairs.insert(pairs.end(), file_pairs[i].begin(), file_pairs[i].end());
  }
  if (pairs.empty()) throw Error("offsets: the files share no frame with a pose");
  if (!args.regressor.empty()) return regressorCommand(args, pairs, file_pairs);
  const JointOffsets offsets = fitJointOffsets(pairs);
  const auto [before, after] = errorBeforeAfter(
      pairs, [&](const Skeleton& pose) { return applyJointOffsets(pose, offsets); });
  std::fprintf(stderr,
               "offsets: %zu frames from %zu files; mean joint error on them %.1f -> %.1f mm\n",
               pairs.size(), args.truth.size(), before, after);
  const std::string step = jointOffsetsStep(offsets);
  if (args.out.empty())
    std::fputs(step.c_str(), stdout);
  else
    writeTextFile(args.out, step);
  return 0;
}

int armPriorCommand(const ArmPriorArgs& args) {
  if (!(args.spacing >= 0)) throw Error("arm-prior: --spacing must be 0 or more");
  std::vector<Skeleton> poses;
  for (const std::string& path : args.joints)
    for (const PoseRow& row : readJointsCsv(path)) poses.push_back(row.pose);
  const ArmPosePrior prior = ArmPosePrior::fromPoses(poses, args.spacing);
  if (prior.size() == 0) throw Error("arm-prior: the files hold no pose with both arms");
  prior.write(args.out);
  std::fprintf(stderr, "arm-prior: %zu arm poses from %zu frames of %zu files -> %s\n",
               prior.size(), poses.size(), args.joints.size(), args.out.c_str());
  return 0;
}

int evalCommand(const EvalArgs& args) {
  const auto truth = readJointsCsv(args.truth);
  const auto estimate = readJointsCsv(args.estimate);
  const EvalResult r = evaluatePoses(truth, estimate);
  std::printf("%s\n", evalSummaryText(r).c_str());
  if (!args.out.empty()) {
    writeEvalOutputs(r, args.out);
    std::printf("wrote %s/eval.json, per_frame.csv, error_over_frames.png, per_joint.png\n",
                args.out.c_str());
  }
  return 0;
}

int masksCommand(const MasksArgs& args) {
  int missing = 0;
  const std::vector<MaskScoreRow> rows = scoreDatasetMasks(args.truth, args.estimate, &missing);
  const MaskScoreSummary s = summariseMaskScores(rows, missing);
  std::printf(
      "%d masks (%d missing): IoU mean %.3f, 10th percentile %.3f; person missed %.1f%%, false "
      "positive %.1f%%\n",
      s.masks, s.missing, s.iou_mean, s.iou_p10, 100 * s.missed_mean, 100 * s.false_positive_mean);
  // The same over the frames with the subject inside the capture volume, where the cameras decide
  // together (a subject outside it is neither carved nor tracked).
  const std::set<int> inside = framesInsideVolume(args.truth);
  std::vector<MaskScoreRow> kept;
  for (const MaskScoreRow& r : rows)
    if (inside.count(r.frame)) kept.push_back(r);
  if (!inside.empty() && !kept.empty()) {
    const MaskScoreSummary k = summariseMaskScores(kept, 0);
    std::printf(
        "inside the capture volume (%zu frames, every true joint within rig.yaml's volume): %d "
        "masks: IoU mean %.3f, 10th percentile %.3f; person missed %.1f%%, false positive %.1f%%\n",
        inside.size(), k.masks, k.iou_mean, k.iou_p10, 100 * k.missed_mean,
        100 * k.false_positive_mean);
  }
  if (!args.out.empty()) {
    std::string csv = "frame,camera,iou,missed,false_positive\n";
    for (const MaskScoreRow& r : rows)
      csv += std::to_string(r.frame) + "," + r.camera + "," + std::to_string(r.score.iou) + "," +
             std::to_string(r.score.missed) + "," + std::to_string(r.score.false_positive) + "\n";
    writeTextFile(args.out, csv);
    std::printf("wrote %s\n", args.out.c_str());
  }
  return 0;
}

std::function<void(int, int)> terminalProgress(const std::string& what, bool quiet) {
  const bool tty = !quiet && isatty(STDERR_FILENO);
  return [tty, what](int done, int total) {
    if (tty && (done % 10 == 0 || done == total))
      std::fprintf(stderr, "\r%s: %d/%d frames", what.c_str(), done, total);
    if (tty && done == total) std::fprintf(stderr, "\n");
  };
}

int synthCommand(const SynthArgs& args) {
  SynthOptions o;
  o.motion = args.motion;
  o.body = args.body;
  o.rig = args.rig;
  o.noise = args.noise;
  o.frames = args.frames;
  o.seed = args.seed;
  o.fps = args.fps;
  o.images = args.images;
  o.scene = args.scene;
  o.image_format = args.image_format;
  o.body_assets = args.body_assets;
  o.out = args.out;
#ifdef __GLIBC__
  // The generator's per-frame image temporaries otherwise make glibc give the heap top back and
  // fault it in again every frame (with the MakeHuman body, over half the run time).
  mallopt(M_TOP_PAD, 64 << 20);
#endif
  const SynthSummary s = generateDataset(o, terminalProgress("synth", args.quiet));
  std::printf("wrote %s: %d frames x %d cameras (%d camera frames dropped) in %.1f s\n",
              args.out.c_str(), s.frames, s.cameras, s.camera_frames_dropped, s.seconds);
  return 0;
}

}  // namespace voxcap::cli

#include "voxcap/pipeline/runner.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>

#include "voxcap/core/error.h"
#include "voxcap/core/parallel.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/io/joints_csv.h"
#include "voxcap/pipeline/checkpoint.h"
#include "voxcap/pipeline/dump_writer.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr double kCheckpointSeconds = 1.0;

namespace voxcap {

void parseFrameRange(const std::string& text, int& first, int& end) {
  const auto colon = text.find(':');
  auto parse = [&](const std::string& s, int fallback) {
    if (s.empty()) return fallback;
    if (s.find_first_not_of("0123456789") != std::string::npos)
      throw Error("--frames '" + text + "': expected A:B with non-negative frame numbers");
    try {
      return std::stoi(s);
    } catch (const std::out_of_range&) {
      throw Error("--frames '" + text + "': frame number " + s + " is too large");
    }
  };
  if (colon == std::string::npos)
    throw Error("--frames '" + text + "': expected A:B (B exclusive), A: or :B");
  first = parse(text.substr(0, colon), 0);
  end = parse(text.substr(colon + 1), -1);
  if (end >= 0 && end <= first) throw Error("--frames '" + text + "': the range is empty");
}

namespace {

nlohmann::json summaryJson(const Pipeline& pipeline, const Dataset& dataset, const RunOptions& opt,
                           const RunSummary& s, int first, int end) {
  nlohmann::json j;
  j["pipeline"] = pipeline.name();
  j["stages_config"] = pipeline.describe();
  j["dataset"] = dataset.dir();
  j["frames"] = {{"first", first},
                 {"end", end},
                 {"total", s.frames_total},
                 {"ok", s.frames_ok},
                 {"failed", s.frames_failed}};
  if (s.resumed_from >= 0)
    j["frames"]["resumed_from"] = s.resumed_from;  // counts and timings cover this call
  j["camera_frames_missing"] = s.camera_frames_missing;
  j["wall_seconds"] = s.wall_seconds;
  j["fps_end_to_end"] = s.fps;
  nlohmann::json stages = nlohmann::json::array();
  for (const StageStats& st : s.stages)
    stages.push_back({{"type", st.type},
                      {"frames_processed", st.frames_processed},
                      {"frames_failed", st.frames_failed},
                      {"mean_ms", st.meanMs()},
                      {"max_ms", st.max_ms}});
  j["stages"] = stages;
  j["failures"] = s.failures;
  if (!s.joints_csv.empty()) j["joints_csv"] = s.joints_csv;
  return j;
}

// The frames a resumed run keeps: the records of .voxcap-frames up to `last`.
std::vector<PoseRecord> finishedFrames(const std::string& records_path, int last) {
  std::ifstream rec(records_path);
  if (!rec)
    throw fileError(records_path,
                    "cannot be read to resume (the checkpoint has no frame records beside it)");
  std::vector<PoseRecord> out;
  for (std::string line; std::getline(rec, line);) {
    if (line.empty()) continue;
    PoseRecord r;
    try {
      r = parseFrameRecord(line);
    } catch (const Error&) {
      break;  // a line cut off by the kill
    }
    if (r.frame > last) break;
    out.push_back(std::move(r));
  }
  if (out.empty() || out.back().frame != last)
    throw fileError(records_path, "ends before frame " + std::to_string(last) +
                                      ", which the checkpoint counts as done");
  return out;
}

// The sinks' outputs; a failed one is reported, the run is not lost.
void writeSinks(const RunSinks& sinks, const std::string& out_dir, RunSummary& summary) {
  for (const auto& sink : sinks) {
    if (!sink->wants(summary)) continue;
    const std::string path = (fs::path(out_dir) / sink->file()).string();
    try {
      sink->write(path, summary);
      summary.outputs.push_back(path);
    } catch (const std::exception& e) {
      spdlog::warn("{} not written: {}", path, e.what());
    }
  }
}

}  // namespace

RunSummary runPipeline(Pipeline& pipeline, const std::shared_ptr<Dataset>& dataset,
                       const RunOptions& options) {
  if (options.out_dir.empty()) throw Error("no output folder given (--out DIR)");
  createOutputFolder(options.out_dir);
  const int first = options.first_frame;
  const int end = options.end_frame < 0 ? dataset->frameCount()
                                        : std::min(options.end_frame, dataset->frameCount());
  if (first >= end)
    throw Error("no frames to run: range [" + std::to_string(first) + ", " + std::to_string(end) +
                ") of a dataset with " + std::to_string(dataset->frameCount()) + " frames");

  StageContext context;
  context.rig = dataset->rig();
  context.dataset_dir = dataset->dir();
  context.cache_dir = (fs::path(options.out_dir) / "cache").string();
  for (PipelineStep& step : pipeline.steps())
    if (step.dump)
      step.stage->setDumpDir((fs::path(options.out_dir) / "dumps" / step.stage->type()).string());
  pipeline.initialize(context);

  RunSummary summary;
  for (const PipelineStep& step : pipeline.steps()) summary.stages.push_back({step.stage->type()});
  // --resume: the stages' state and the finished frames' outputs from the checkpoint.
  const std::string checkpoint_path = (fs::path(options.out_dir) / ".voxcap-checkpoint").string();
  const std::string records_path = (fs::path(options.out_dir) / ".voxcap-frames").string();
  Checkpoint checkpoint{pipeline.describe(), dataset->dir(), first, end, first - 1, {}};
  PoseTrack track;
  track.fps = dataset->rig().fps > 0 ? dataset->rig().fps : 60.0;
  summary.joints_csv = pipeline.outputType() == PayloadType::Pose
                           ? (fs::path(options.out_dir) / "joints.csv").string()
                           : "";
  if (options.resume) {
    if (const auto saved = readCheckpoint(checkpoint_path)) {
      if (saved->pipeline != checkpoint.pipeline || saved->dataset != checkpoint.dataset ||
          saved->first != first || saved->end != end ||
          saved->states.size() != pipeline.steps().size())
        throw fileError(checkpoint_path,
                        "is from another run (pipeline, options, dataset or frame range differ); "
                        "run without --resume, or use another --out");
      for (size_t s = 0; s < pipeline.steps().size(); ++s)
        pipeline.steps()[s].stage->restoreState(saved->states[s]);
      checkpoint.last_frame = saved->last_frame;
      if (!summary.joints_csv.empty() && saved->last_frame >= first)
        track.frames = finishedFrames(records_path, saved->last_frame);
      summary.resumed_from = saved->last_frame + 1;
      spdlog::info("resuming {} after frame {} ({} frames already done)", options.out_dir,
                   saved->last_frame, saved->last_frame + 1 - first);
    } else {
      spdlog::warn("--resume: no checkpoint in {}; starting at frame {}", options.out_dir, first);
    }
  }
  std::unique_ptr<JointsCsvWriter> joints;
  std::ofstream records;
  if (!summary.joints_csv.empty()) {
    joints = std::make_unique<JointsCsvWriter>(summary.joints_csv);
    records.open(records_path, std::ios::binary | std::ios::trunc);
    for (const PoseRecord& r : track.frames) {
      joints->write(r.frame, r.pose);
      records << frameRecordLine(r) << '\n';
    }
    records.flush();
  }

  const bool tty = options.progress && isatty(STDERR_FILENO);
  const auto run_start = Clock::now();
  auto last_checkpoint = run_start;
  // With more than one thread, the next frame's files are read while this frame runs.
  std::optional<FrameSet> next;
  std::unique_ptr<BackgroundTask> reading;
  const Stage* reader = pipeline.steps().empty() ? nullptr : pipeline.steps().front().stage.get();
  for (int f = checkpoint.last_frame + 1; f < end; ++f) {
    if (reading) reading->wait();
    FrameContext frame(next ? std::move(*next) : dataset->frame(f));
    next.reset();
    reading.reset();
    if (reader && threadsAllowed() > 1 && f + 1 < end) {
      next = dataset->frame(f + 1);
      reading = std::make_unique<BackgroundTask>([reader, ahead = *next] {
        try {
          reader->prefetch(ahead);
        } catch (...) {
          // The frame's own stage reads it again and reports what failed.
        }
      });
    }
    Payload payload = frame.frames;
    bool ok = true;
    for (size_t s = 0; s < pipeline.steps().size(); ++s) {
      PipelineStep& step = pipeline.steps()[s];
      StageStats& stats = summary.stages[s];
      const auto t0 = Clock::now();
      try {
        payload = step.stage->process(payload, frame);
      } catch (const std::exception& e) {
        ++stats.frames_failed;
        summary.failures.push_back("frame " + std::to_string(f) + ": stage " + step.stage->type() +
                                   ": " + e.what());
        spdlog::warn("{} (frame skipped)", summary.failures.back());
        ok = false;
        break;
      }
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      ++stats.frames_processed;
      stats.total_ms += ms;
      stats.max_ms = std::max(stats.max_ms, ms);
      frame.latest.insert_or_assign(payloadType(payload), payload);
      if (step.dump) {
        try {
          writeDump(payload, (fs::path(options.out_dir) / "dumps" / step.stage->type()).string());
        } catch (const std::exception& e) {
          spdlog::warn("frame {}: dump of stage {} failed: {}", f, step.stage->type(), e.what());
        }
      }
    }
    for (const std::string& p : frame.frames.problems()) {
      ++summary.camera_frames_missing;
      spdlog::warn("frame {}: {}", f, p);
    }
    for (const auto& observe : options.frame_observers) {
      try {
        observe(f, frame);
      } catch (const std::exception& e) {
        spdlog::warn("frame {}: frame observer failed: {}", f, e.what());
      }
    }
    ++summary.frames_total;
    ok ? ++summary.frames_ok : ++summary.frames_failed;
    if (joints) {
      const PosePayload* pose = ok ? &std::get<PosePayload>(payload) : nullptr;
      joints->write(f, pose ? pose->pose : Skeleton());
      track.frames.push_back(
          pose ? PoseRecord{f, pose->pose, pose->fitness, pose->reinitialised, pose->model}
               : PoseRecord{f, {}, 0.0, false, std::nullopt});
      records << frameRecordLine(track.frames.back()) << '\n';
    }
    // The frame is complete. At most once every kCheckpointSeconds (and after the last frame) it
    // becomes the one a killed run resumes after: writing the stages' state every frame cost 1 ms
    // of a 17 ms frame, and a resume redoes at most a second's frames (the records past the
    // checkpoint are dropped then, finishedFrames).
    if (f == end - 1 || std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >=
                            kCheckpointSeconds) {
      if (joints) records.flush();
      checkpoint.last_frame = f;
      checkpoint.states.clear();
      for (const PipelineStep& step : pipeline.steps())
        checkpoint.states.push_back(step.stage->saveState());
      writeCheckpoint(checkpoint_path, checkpoint);
      last_checkpoint = Clock::now();
    }
    if (tty) {
      const double secs = std::chrono::duration<double>(Clock::now() - run_start).count();
      const double fps = secs > 0 ? summary.frames_total / secs : 0.0;
      const double eta = fps > 0 ? (end - 1 - f) / fps : 0.0;
      std::fprintf(stderr, "\r%d/%d frames, %.1f fps, ETA %d:%02d   ", f + 1 - first, end - first,
                   fps, static_cast<int>(eta) / 60, static_cast<int>(eta) % 60);
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  if (joints) {
    joints->close();
    summary.poses = std::move(track);
  }
  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - run_start).count();
  summary.fps = summary.wall_seconds > 0 ? summary.frames_total / summary.wall_seconds : 0.0;
  summary.run_json = (fs::path(options.out_dir) / "run.json").string();
  writeTextFile(summary.run_json,
                summaryJson(pipeline, *dataset, options, summary, first, end).dump(2) + "\n");
  writeSinks(options.sinks, options.out_dir, summary);
  return summary;
}

}  // namespace voxcap

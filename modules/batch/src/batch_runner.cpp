#include "voxcap/batch/batch_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <thread>

#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/io/dataset.h"
#include "voxcap/pipeline/runner.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace voxcap {
namespace {

// How often the batch looks at its children, and redraws progress on a terminal.
constexpr auto kPollInterval = std::chrono::milliseconds(200);
constexpr double kProgressSeconds = 1.0;
// Without a terminal (a log file, a cluster's output), a progress line this often.
constexpr double kLogProgressSeconds = 30.0;

// Frames the take's run has finished so far: rows of its streaming joints.csv, read from where
// the last look stopped (a long take's file is not read whole every second); -1 before it exists.
struct FrameCounter {
  std::streamoff read = 0;
  int lines = 0;

  int framesDone(const std::string& take_dir) {
    std::ifstream in(fs::path(take_dir) / "joints.csv.partial", std::ios::binary);
    if (!in) return -1;
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (size < read) read = 0, lines = 0;  // rewritten (a resumed run starts the file again)
    in.seekg(read);
    char buf[1 << 16];
    while (in.read(buf, sizeof(buf)) || in.gcount() > 0) {
      lines += static_cast<int>(std::count(buf, buf + in.gcount(), '\n'));
      read += in.gcount();
    }
    return std::max(0, lines - 1);  // less the header
  }
};

struct Running {
  int index = 0;
  pid_t pid = 0;
  Clock::time_point start;
  int total_frames = -1;  // -1: not known
  FrameCounter counter;
  TakeRecord record;
};

// Frames of the take's range, from its dataset; -1 when the dataset cannot be read (the take's
// own run says why).
int framesOf(const Take& take) {
  try {
    const auto dataset = Dataset::open(take.dataset);
    int first = 0, end = -1;
    if (!take.frames.empty()) parseFrameRange(take.frames, first, end);
    const int last = end < 0 ? dataset->frameCount() : std::min(end, dataset->frameCount());
    return std::max(0, last - first);
  } catch (const std::exception&) {
    return -1;
  }
}

pid_t startTake(const std::string& voxcap, const std::vector<std::string>& args,
                const std::string& log_path) {
  std::vector<std::string> argv_text = {voxcap};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0)
    throw Error(std::string("cannot start a take: fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // The take ends with the batch, even when the batch is killed outright.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(128 + SIGTERM);
    const int log = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int null = open("/dev/null", O_RDONLY);
    if (log >= 0) dup2(log, STDOUT_FILENO), dup2(log, STDERR_FILENO);
    if (null >= 0) dup2(null, STDIN_FILENO);
    execv(voxcap.c_str(), argv.data());
    std::fprintf(stderr, "voxcap: error: cannot run %s: %s\n", voxcap.c_str(),
                 std::strerror(errno));
    _exit(127);
  }
  return pid;
}

void finish(const Take& take, const std::string& out_dir, Running& r, int status) {
  const std::string dir = takeFolder(out_dir, take);
  r.record.seconds = std::chrono::duration<double>(Clock::now() - r.start).count();
  r.record.exit_code = WIFEXITED(status)     ? WEXITSTATUS(status)
                       : WIFSIGNALED(status) ? 128 + WTERMSIG(status)
                                             : -1;
  r.record.error.clear();
  if (r.record.exit_code == 0)
    r.record.error = noFrameError(dir);
  else if (WIFSIGNALED(status))
    r.record.error = std::string("killed by signal ") + strsignal(WTERMSIG(status));
  else
    r.record.error = errorFromLog((fs::path(dir) / "log.txt").string());
  if (r.record.exit_code != 0 && r.record.error.empty())
    r.record.error = "exit code " + std::to_string(r.record.exit_code) + " (see log.txt)";
  r.record.state = r.record.error.empty() ? "ok" : "failed";
  writeTakeState(out_dir, take, r.record);
}

std::string progressLine(const Manifest& m, std::vector<Running>& running,
                         const std::string& out_dir, int done, int failed, int total) {
  std::string line = "[batch] " + std::to_string(done) + "/" + std::to_string(total) + " done";
  if (failed) line += " (" + std::to_string(failed) + " failed)";
  for (Running& r : running) {
    const Take& t = m.takes[r.index];
    const int f = r.counter.framesDone(takeFolder(out_dir, t));
    line += " | " + t.name + " ";
    line += f < 0 ? std::string("starting")
                  : std::to_string(f) + "/" +
                        (r.total_frames < 0 ? "?" : std::to_string(r.total_frames));
  }
  return line;
}

}  // namespace

std::vector<std::string> takeArguments(const Take& take, const std::string& out_dir, bool resume) {
  std::vector<std::string> a = {"run",        take.pipeline, "--dataset",
                                take.dataset, "--out",       takeFolder(out_dir, take),
                                "--quiet"};
  if (!take.frames.empty()) a.insert(a.end(), {"--frames", take.frames});
  if (resume) a.push_back("--resume");
  a.insert(a.end(), take.overrides.begin(), take.overrides.end());
  return a;
}

BatchSummary runBatch(const Manifest& manifest, const BatchOptions& options) {
  if (options.jobs < 1)
    throw Error("--jobs must be 1 or more, not " + std::to_string(options.jobs));
  for (int i : options.only)
    if (i < 0 || i >= static_cast<int>(manifest.takes.size()))
      throw Error(manifest.path + ": no take " + std::to_string(i) + " (it has " +
                  std::to_string(manifest.takes.size()) + ", numbered from 0)");
  createOutputFolder(options.out_dir);
  std::vector<int> selected = options.only;
  if (selected.empty())
    for (int i = 0; i < static_cast<int>(manifest.takes.size()); ++i) selected.push_back(i);

  // What to start: every selected take, less the finished ones when resuming.
  std::deque<std::pair<int, bool>> queue;  // take index, continue it with --resume
  int skipped = 0;
  for (int i : selected) {
    const Take& t = manifest.takes[i];
    const TakeRecord before = readTakeRecord(options.out_dir, t);
    if (options.resume && before.state == "ok") {
      ++skipped;
      continue;
    }
    const bool started = before.state != "pending";
    if (!options.resume && started) fs::remove_all(takeFolder(options.out_dir, t));
    queue.emplace_back(i, options.resume && started);
  }
  if (skipped)
    spdlog::info("batch: {} of {} takes already finished; {} to run", skipped, selected.size(),
                 queue.size());

  const bool tty = options.progress && isatty(STDERR_FILENO);
  const int total = static_cast<int>(selected.size());
  int done = skipped, failed = 0;
  std::vector<Running> running;
  auto last_progress = Clock::now();
  while (!queue.empty() || !running.empty()) {
    while (!queue.empty() && static_cast<int>(running.size()) < options.jobs) {
      const auto [index, resume] = queue.front();
      queue.pop_front();
      const Take& t = manifest.takes[index];
      const std::string dir = takeFolder(options.out_dir, t);
      createOutputFolder(dir);
      Running r;
      r.index = index;
      r.record = readTakeRecord(options.out_dir, t);
      r.record.state = "running";
      r.record.exit_code = -1;
      r.record.error.clear();
      ++r.record.attempts;
      writeTakeState(options.out_dir, t, r.record);
      r.total_frames = framesOf(t);
      r.start = Clock::now();
      r.pid = startTake(options.voxcap, takeArguments(t, options.out_dir, resume),
                        (fs::path(dir) / "log.txt").string());
      if (options.progress && !tty)
        std::fprintf(stderr, "[batch] %s: started%s\n", t.name.c_str(),
                     resume ? " (resuming)" : "");
      running.push_back(std::move(r));
    }
    std::this_thread::sleep_for(kPollInterval);
    for (std::size_t k = 0; k < running.size();) {
      int status = 0;
      if (waitpid(running[k].pid, &status, WNOHANG) != running[k].pid) {
        ++k;
        continue;
      }
      const Take& t = manifest.takes[running[k].index];
      finish(t, options.out_dir, running[k], status);
      ++done;
      if (running[k].record.state != "ok") ++failed;
      if (options.progress) {
        if (tty) std::fprintf(stderr, "\r\033[K");
        std::fprintf(stderr, "[batch] %s: %s in %.1f s%s%s (%d/%d done)\n", t.name.c_str(),
                     running[k].record.state.c_str(), running[k].record.seconds,
                     running[k].record.error.empty() ? "" : ": ", running[k].record.error.c_str(),
                     done, total);
      }
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
    }
    const double since = std::chrono::duration<double>(Clock::now() - last_progress).count();
    if (options.progress && since >= (tty ? kProgressSeconds : kLogProgressSeconds)) {
      std::fprintf(stderr, tty ? "\r\033[K%s" : "%s\n",
                   progressLine(manifest, running, options.out_dir, done, failed, total).c_str());
      last_progress = Clock::now();
    }
  }
  if (tty) std::fprintf(stderr, "\r\033[K");
  return options.write_summary ? writeBatchSummary(manifest, options.out_dir)
                               : summariseBatch(manifest, options.out_dir);
}

}  // namespace voxcap

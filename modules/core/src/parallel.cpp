#include "voxcap/core/parallel.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <atomic>
#include <thread>

namespace voxcap {
namespace {
// One thread until a ThreadLimit says more: tasks then run inline, in order.
std::atomic<int> g_threads{1};
}  // namespace

struct ThreadLimit::Control {
  tbb::global_control control;
  int previous;
  Control(int threads, int previous_threads)
      : control(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads)),
        previous(previous_threads) {}
};

ThreadLimit::ThreadLimit(int threads) {
  int n = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  if (n < 1) n = 1;
  control_ = std::make_unique<Control>(n, g_threads.exchange(n));
}

ThreadLimit::~ThreadLimit() { g_threads = control_->previous; }

int threadsAllowed() { return g_threads; }

void parallelFor(int n, const std::function<void(int)>& body) {
  if (n <= 0) return;
  if (g_threads <= 1) {
    for (int i = 0; i < n; ++i) body(i);
    return;
  }
  tbb::parallel_for(0, n, 1, [&](int i) { body(i); });
}

struct BackgroundTask::Group {
  tbb::task_group group;
};

BackgroundTask::BackgroundTask(std::function<void()> task) : task_(std::move(task)) {
  if (g_threads <= 1) return;
  group_ = std::make_unique<Group>();
  group_->group.run([this] { task_(); });
}

// Not waited for on one thread, the task is dropped: nobody asked for its result.
BackgroundTask::~BackgroundTask() {
  if (group_ && !done_) group_->group.wait();
}

void BackgroundTask::wait() {
  if (done_) return;
  done_ = true;
  if (group_)
    group_->group.wait();
  else
    task_();
}

}  // namespace voxcap

#pragma once
// Work spread over threads (TBB) where each task writes only its own result, so that a run gives
// the same numbers on any number of threads. A run allows one thread unless told otherwise
// (`voxcap run --threads N`): the speed figures are one core's.

#include <functional>
#include <memory>

namespace voxcap {

// Calls body(i) for every i in [0, n), on as many threads as the current ThreadLimit allows.
void parallelFor(int n, const std::function<void(int)>& body);

// While it lives, parallelFor uses at most `threads` threads (0: one per core).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Control;
  std::unique_ptr<Control> control_;
};

// A task run beside the caller's own work when the ThreadLimit allows a second thread, else at
// wait(); wait() returns once it has run. Destroyed unwaited, it waits for a task already handed
// to another thread and drops one that was not. The task must not throw.
class BackgroundTask {
 public:
  explicit BackgroundTask(std::function<void()> task);
  ~BackgroundTask();
  BackgroundTask(const BackgroundTask&) = delete;
  BackgroundTask& operator=(const BackgroundTask&) = delete;
  void wait();

 private:
  struct Group;
  std::function<void()> task_;
  std::unique_ptr<Group> group_;  // set when the task was handed to another thread
  bool done_ = false;
};

// The threads parallelFor may use now.
int threadsAllowed();

}  // namespace voxcap

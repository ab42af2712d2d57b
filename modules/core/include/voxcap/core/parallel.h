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

// The threads parallelFor may use now.
int threadsAllowed();

}  // namespace voxcap

// A tbb::task_group that waits for its tasks when it goes out of scope, so that a stage which returns early
// (an error, a cancellation) never leaves a task running on data it is about to free. An exception from a
// task reaches whoever calls wait(); at destruction it is dropped, as the early return has its own status.
#pragma once
#include <tbb/task_group.h>

#include <utility>

namespace voxshell {

class WaitingTaskGroup {
 public:
  WaitingTaskGroup() = default;
  WaitingTaskGroup(const WaitingTaskGroup&) = delete;
  WaitingTaskGroup& operator=(const WaitingTaskGroup&) = delete;
  ~WaitingTaskGroup() {
    try {
      group_.wait();
    } catch (...) {
    }
  }
  template <class F>
  void run(F&& f) {
    group_.run(std::forward<F>(f));
  }
  void wait() { group_.wait(); }

 private:
  tbb::task_group group_;
};

}  // namespace voxshell

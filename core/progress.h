// Progress and cancellation for long offline steps, in the manner of OpenVDB's interrupter: the callback gets
// the stage name and the fraction done, and returns false to cancel. It is called from one thread at a time,
// at most about a hundred times a stage; workers only bump an atomic counter.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

namespace voxshell {

using ProgressFn = std::function<bool(const std::string& stage, double fraction)>;

class Progress {
 public:
  explicit Progress(ProgressFn fn) : fn_(std::move(fn)) {}

  void stage(const std::string& name, uint64_t total) {
    std::lock_guard<std::mutex> lock(mutex_);
    name_ = name;
    total_ = total ? total : 1;
    done_ = 0;
    next_report_ = 0;
    report_locked(0);
  }
  // Thread-safe. Returns false once cancelled.
  bool advance(uint64_t n) {
    if (cancelled_.load(std::memory_order_relaxed)) return false;
    if (!fn_) return true;
    const uint64_t d = done_.fetch_add(n, std::memory_order_relaxed) + n;
    if (d >= next_report_.load(std::memory_order_relaxed)) {
      std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
      if (lock.owns_lock() && d >= next_report_) {
        next_report_ = d + total_ / 100 + 1;
        report_locked(double(d) / double(total_));
      }
    }
    return !cancelled_.load(std::memory_order_relaxed);
  }
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }
  void finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    report_locked(1.0);
  }

 private:
  void report_locked(double f) {
    if (fn_ && !fn_(name_, f > 1 ? 1 : f)) cancelled_ = true;
  }
  ProgressFn fn_;
  std::mutex mutex_;
  std::string name_;
  uint64_t total_ = 1;
  std::atomic<uint64_t> done_{0}, next_report_{0};
  std::atomic<bool> cancelled_{false};
};

}  // namespace voxshell

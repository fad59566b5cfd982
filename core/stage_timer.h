// Wall-clock time of consecutive stages: lap(name) records the time since the previous lap (or since the
// timer was made) under that name. What the offline stages report as stage_seconds.
#pragma once
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace voxshell {

using StageSeconds = std::vector<std::pair<std::string, double>>;

class StageTimer {
 public:
  explicit StageTimer(StageSeconds* out) : out_(out), t_(std::chrono::steady_clock::now()) {}
  void lap(const char* name) {
    const auto now = std::chrono::steady_clock::now();
    if (out_) out_->emplace_back(name, std::chrono::duration<double>(now - t_).count());
    t_ = now;
  }

 private:
  StageSeconds* out_;
  std::chrono::steady_clock::time_point t_;
};

// Seconds since t0.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace voxshell

// How long this machine holds a spinning thread off the CPU (`voxshell bench stalls`): the largest gap
// between two readings of the clock in a busy loop, and how many gaps pass 100 us and 1 ms, with whose they
// were (this kernel's preemptions of the thread, the hypervisor's steal time). A haptic loop can do no
// better than this.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace voxshell::bench {

struct StallReport {
  double duration_s = 0, max_gap_us = 0, stalled_ms = 0;
  uint64_t gaps_over_100us = 0, gaps_over_1ms = 0, readings = 0;
  double steal_ms = -1;   // the machine's steal time over the run (all virtual CPUs); -1: not reported
  long preemptions = -1;  // involuntary context switches of the thread; -1: not reported
};

// Spins on the calling thread for `seconds`.
StallReport measure_stalls(double seconds);

nlohmann::json stall_json(const StallReport& r);
std::string stall_summary(const StallReport& r);

}  // namespace voxshell::bench

#include "benchmarks/stalls_bench.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace voxshell::bench {
namespace {

// The machine's steal time so far (/proc/stat: time the hypervisor ran something else on our virtual CPUs),
// in ms; -1 where the kernel does not say.
double steal_ms() {
  std::FILE* f = std::fopen("/proc/stat", "r");
  if (!f) return -1;
  unsigned long long v[8] = {};
  const int n = std::fscanf(f, "cpu %llu %llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3],
                            &v[4], &v[5], &v[6], &v[7]);
  std::fclose(f);
  const long hz = sysconf(_SC_CLK_TCK);
  return n == 8 && hz > 0 ? double(v[7]) * 1e3 / double(hz) : -1;
}

// Involuntary context switches of the calling thread: how often this (guest) kernel preempted it.
long preemptions() {
  rusage u{};
  return getrusage(RUSAGE_THREAD, &u) == 0 ? u.ru_nivcsw : -1;
}

}  // namespace

StallReport measure_stalls(double seconds) {
  using clock = std::chrono::steady_clock;
  StallReport r;
  r.duration_s = seconds;
  const double steal0 = steal_ms();
  const long preempted0 = preemptions();
  const clock::time_point t0 = clock::now();
  const clock::time_point end =
      t0 + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(seconds));
  auto last = t0;
  double max_gap = 0, stalled = 0;  // stalled: the gaps over 100 us, summed
  for (auto t = clock::now(); t < end; t = clock::now(), ++r.readings) {
    const double g = std::chrono::duration<double>(t - last).count();
    max_gap = std::max(max_gap, g);
    r.gaps_over_100us += g > 100e-6;
    r.gaps_over_1ms += g > 1e-3;
    stalled += g > 100e-6 ? g : 0;
    last = t;
  }
  const double steal1 = steal_ms();
  const long preempted1 = preemptions();
  r.max_gap_us = max_gap * 1e6;
  r.stalled_ms = stalled * 1e3;
  r.steal_ms = steal0 >= 0 && steal1 >= 0 ? steal1 - steal0 : -1.0;
  r.preemptions = preempted0 >= 0 && preempted1 >= 0 ? preempted1 - preempted0 : -1L;
  return r;
}

nlohmann::json stall_json(const StallReport& r) {
  return {{"duration_s", r.duration_s},           {"max_gap_us", r.max_gap_us},
          {"gaps_over_100us", r.gaps_over_100us}, {"gaps_over_1ms", r.gaps_over_1ms},
          {"stalled_ms", r.stalled_ms},           {"steal_ms", r.steal_ms},
          {"preemptions", r.preemptions},         {"readings", r.readings}};
}

std::string stall_summary(const StallReport& r) {
  char buf[320];
  std::snprintf(
      buf, sizeof buf,
      "a spinning thread for %.1f s: largest stall %.1f us, %llu stalls over 100 us, %llu over 1 ms, %.1f ms "
      "stalled; steal time %.1f ms, %ld preemptions\n",
      r.duration_s, r.max_gap_us, (unsigned long long)r.gaps_over_100us, (unsigned long long)r.gaps_over_1ms,
      r.stalled_ms, r.steal_ms, r.preemptions);
  return buf;
}

}  // namespace voxshell::bench

// The fixed-rate haptic loop thread (voxshell/haptic_loop.h).
#include "voxshell/haptic_loop.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <new>
#include <thread>

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#endif

#include "triple_buffer.h"

struct vs_loop {
  vs_loop_options options{0, 200, -1, 0};
  std::atomic<uint32_t> realtime{0};
  vs_sim* sim;
  vs_device device;
  std::chrono::nanoseconds period;
  std::thread thread;
  std::atomic<bool> running{false};
  voxshell::TripleBuffer<vs_scene_update> scene;
  voxshell::TripleBuffer<vs_sim_output> latest;
  std::atomic<uint64_t> ticks{0}, misses{0}, dropped{0}, updates{0}, read_failures{0}, max_tick_ns{0},
      sum_tick_ns{0}, max_period_ns{0}, overruns{0};
  // Tick times in log-spaced bins (32 per octave of nanoseconds, about 2 % wide): percentiles without storing
  // every tick, written only by the loop's thread.
  static constexpr int kSub = 32, kBins = 64 * kSub;
  std::atomic<uint64_t> tick_hist[kBins] = {};
};

namespace {

int bin_of(uint64_t ns) {
  if (ns < uint64_t(vs_loop::kSub)) return int(ns);
  const int msb = 63 - __builtin_clzll(ns);
  const int sub = int((ns >> (msb - 5)) & (vs_loop::kSub - 1));  // the 5 bits after the leading one
  return (msb - 4) * vs_loop::kSub + sub;
}
// The upper edge of bin b, in ns.
double bin_top(int b) {
  if (b < vs_loop::kSub) return double(b + 1);
  const int msb = b / vs_loop::kSub + 4, sub = b % vs_loop::kSub;
  return std::ldexp(double(vs_loop::kSub + sub + 1), msb - 5);
}

void raise_max(std::atomic<uint64_t>& a, uint64_t v) {
  uint64_t cur = a.load(std::memory_order_relaxed);
  while (v > cur && !a.compare_exchange_weak(cur, v, std::memory_order_relaxed)) {
  }
}

// The loop thread's scheduling, as asked: a real-time priority, a CPU, no timer slack. Linux only; elsewhere
// (or without the privilege) the thread runs as created and stats.realtime says so.
void set_up_thread(vs_loop* L) {
#if defined(__linux__)
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  if (L->options.cpu >= 0 && L->options.cpu < CPU_SETSIZE) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(L->options.cpu, &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  }
  if (L->options.priority > 0) {
    sched_param p{};
    p.sched_priority = L->options.priority;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0) L->realtime.store(1);
  }
#else
  (void)L;
#endif
}

void run(vs_loop* L) {
  using clock = std::chrono::steady_clock;
  set_up_thread(L);
  const std::chrono::microseconds spin(L->options.spin_us);
  const clock::time_point start = clock::now();
  clock::time_point previous = start;
  for (uint64_t k = 0; L->running.load(std::memory_order_acquire); ++k) {
    // Sleep to shortly before the tick, then spin to it: a sleep alone wakes tens of microseconds late.
    const clock::time_point due = start + L->period * k;
    if (spin.count() > 0) {
      std::this_thread::sleep_until(due - spin);
      while (clock::now() < due) {
      }
    } else {
      std::this_thread::sleep_until(due);
    }
    const clock::time_point t0 = clock::now();
    if (k)
      raise_max(L->max_period_ns,
                uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(t0 - previous).count()));
    previous = t0;
    if (L->scene.take()) {
      const vs_scene_update& u = L->scene.read_slot();
      for (uint32_t i = 0; i < u.count && i < VS_SIM_MAX_VOXMAPS; ++i)
        vs_sim_set_voxmap(L->sim, i, &u.poses[i], u.active[i]);
      L->updates.fetch_add(1, std::memory_order_relaxed);
    }
    vs_sim_output& out = L->latest.write_slot();
    if (L->device.style == VS_DEVICE_ADMITTANCE) {
      double f[3], m[3];
      if (L->device.read_wrench(L->device.user, f, m) == 0) {
        vs_sim_tick_admittance(L->sim, f, m, &out);  // an error holds the handle and zeroes the output
      } else {
        const double zero[3] = {0, 0, 0};
        vs_sim_tick_admittance(L->sim, zero, zero, &out);  // no reading: the user lets go for this tick
        L->read_failures.fetch_add(1, std::memory_order_relaxed);
      }
      L->device.write_pose(L->device.user, &out.handle);
    } else {
      vs_body_state handle;
      if (L->device.read(L->device.user, &handle) == 0) {
        vs_sim_tick(L->sim, &handle, &out);  // an error zeroes the output
      } else {
        std::memset(&out, 0, sizeof out);
        L->read_failures.fetch_add(1, std::memory_order_relaxed);
      }
      L->device.write(L->device.user, out.force, out.torque);
    }
    L->latest.publish();
    const clock::time_point t1 = clock::now();
    const uint64_t ns = uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
    L->sum_tick_ns.fetch_add(ns, std::memory_order_relaxed);
    raise_max(L->max_tick_ns, ns);
    L->tick_hist[bin_of(ns)].fetch_add(1, std::memory_order_relaxed);
    if (t1 > start + L->period * (k + 1)) {
      L->misses.fetch_add(1, std::memory_order_relaxed);
      if (t1 - t0 > L->period) L->overruns.fetch_add(1, std::memory_order_relaxed);
      if (L->options.drop_missed) {
        // Go on at the first tick boundary still ahead: the ones passed meanwhile are not run.
        const uint64_t passed = uint64_t((t1 - start) / L->period);
        if (passed > k + 1) L->dropped.fetch_add(passed - (k + 1), std::memory_order_relaxed);
        k = std::max(k, passed - 1);
      }
    }
    L->ticks.fetch_add(1, std::memory_order_release);
  }
  if (L->device.style != VS_DEVICE_ADMITTANCE) {
    const double zero[3] = {0, 0, 0};
    L->device.write(L->device.user, zero, zero);
  }
}

}  // namespace

extern "C" {

vs_status vs_loop_create(vs_sim* sim, const vs_device* device, double rate_hz, vs_loop** out) {
  if (!out) return VS_ERR_INVALID_ARGUMENT;
  *out = nullptr;
  if (!sim || !device || !(rate_hz > 0) || !(rate_hz <= 100000)) return VS_ERR_INVALID_ARGUMENT;
  if (device->style == VS_DEVICE_IMPEDANCE    ? !device->read || !device->write
      : device->style == VS_DEVICE_ADMITTANCE ? !device->read_wrench || !device->write_pose
                                              : true)
    return VS_ERR_INVALID_ARGUMENT;
  vs_loop* L = new (std::nothrow) vs_loop();
  if (!L) return VS_ERR_OUT_OF_MEMORY;
  L->sim = sim;
  L->device = *device;
  L->period = std::chrono::nanoseconds(int64_t(1e9 / rate_hz));
  *out = L;
  return VS_OK;
}

vs_status vs_loop_set_options(vs_loop* L, const vs_loop_options* o) {
  if (!L || !o || L->running.load() || o->priority < 0 || o->priority > 99 || o->spin_us > 100000)
    return VS_ERR_INVALID_ARGUMENT;
  L->options = *o;
  return VS_OK;
}

vs_status vs_loop_start(vs_loop* L) {
  if (!L || L->running.load()) return VS_ERR_INVALID_ARGUMENT;
  L->running.store(true, std::memory_order_release);
  try {
    L->thread = std::thread(run, L);
  } catch (...) {  // std::system_error: the thread could not start
    L->running.store(false);
    return VS_ERR_SYSTEM;
  }
  return VS_OK;
}

void vs_loop_stop(vs_loop* L) {
  if (!L || !L->thread.joinable()) return;
  L->running.store(false, std::memory_order_release);
  L->thread.join();
}

void vs_loop_destroy(vs_loop* L) {
  vs_loop_stop(L);
  delete L;
}

vs_status vs_loop_publish(vs_loop* L, const vs_scene_update* u) {
  if (!L || !u || u->count > VS_SIM_MAX_VOXMAPS) return VS_ERR_INVALID_ARGUMENT;
  L->scene.write_slot() = *u;
  L->scene.publish();
  return VS_OK;
}

vs_loop_stats vs_loop_get_stats(const vs_loop* L) {
  vs_loop_stats s{};
  if (!L) return s;
  s.ticks = L->ticks.load(std::memory_order_acquire);
  s.realtime = L->realtime.load();
  s.misses = L->misses.load(std::memory_order_relaxed);
  s.overruns = L->overruns.load(std::memory_order_relaxed);
  s.dropped = L->dropped.load(std::memory_order_relaxed);
  s.updates = L->updates.load(std::memory_order_relaxed);
  s.read_failures = L->read_failures.load(std::memory_order_relaxed);
  s.max_tick_us = double(L->max_tick_ns.load(std::memory_order_relaxed)) / 1000;
  s.mean_tick_us =
      s.ticks ? double(L->sum_tick_ns.load(std::memory_order_relaxed)) / 1000 / double(s.ticks) : 0;
  s.max_period_us = double(L->max_period_ns.load(std::memory_order_relaxed)) / 1000;
  uint64_t total = 0;
  for (const auto& h : L->tick_hist) total += h.load(std::memory_order_relaxed);
  double* const pct[3] = {&s.p50_tick_us, &s.p99_tick_us, &s.p999_tick_us};
  const double q[3] = {0.5, 0.99, 0.999};
  for (int i = 0; i < 3 && total; ++i) {
    // The smallest bin edge below which at least the fraction q of the ticks fall.
    const uint64_t need = uint64_t(std::ceil(q[i] * double(total)));
    uint64_t run = 0;
    for (int b = 0; b < vs_loop::kBins; ++b) {
      run += L->tick_hist[b].load(std::memory_order_relaxed);
      if (run >= need) {
        *pct[i] = std::min(bin_top(b), double(L->max_tick_ns.load(std::memory_order_relaxed))) / 1000;
        break;
      }
    }
  }
  return s;
}

vs_status vs_loop_latest(vs_loop* L, vs_sim_output* out) {
  if (!L || !out) return VS_ERR_INVALID_ARGUMENT;
  L->latest.take();
  *out = L->latest.read_slot();
  return VS_OK;
}

}  // extern "C"

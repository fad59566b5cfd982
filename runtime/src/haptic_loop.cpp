// The fixed-rate haptic loop thread (voxshell/haptic_loop.h).
#include "voxshell/haptic_loop.h"

#include <atomic>
#include <chrono>
#include <cstring>
#include <new>
#include <thread>

#include "triple_buffer.h"

struct vs_loop {
  vs_sim* sim;
  vs_device device;
  std::chrono::nanoseconds period;
  std::thread thread;
  std::atomic<bool> running{false};
  voxshell::TripleBuffer<vs_scene_update> scene;
  voxshell::TripleBuffer<vs_sim_output> latest;
  std::atomic<uint64_t> ticks{0}, misses{0}, updates{0}, read_failures{0}, max_tick_ns{0}, sum_tick_ns{0},
      max_period_ns{0};
};

namespace {

void raise_max(std::atomic<uint64_t>& a, uint64_t v) {
  uint64_t cur = a.load(std::memory_order_relaxed);
  while (v > cur && !a.compare_exchange_weak(cur, v, std::memory_order_relaxed)) {
  }
}

void run(vs_loop* L) {
  using clock = std::chrono::steady_clock;
  const clock::time_point start = clock::now();
  clock::time_point previous = start;
  for (uint64_t k = 0; L->running.load(std::memory_order_acquire); ++k) {
    std::this_thread::sleep_until(start + L->period * k);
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
    vs_body_state handle;
    vs_sim_output& out = L->latest.write_slot();
    if (L->device.read(L->device.user, &handle) == 0) {
      vs_sim_tick(L->sim, &handle, &out);  // an error zeroes the output
    } else {
      std::memset(&out, 0, sizeof out);
      L->read_failures.fetch_add(1, std::memory_order_relaxed);
    }
    L->device.write(L->device.user, out.force, out.torque);
    L->latest.publish();
    const clock::time_point t1 = clock::now();
    const uint64_t ns = uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
    L->sum_tick_ns.fetch_add(ns, std::memory_order_relaxed);
    raise_max(L->max_tick_ns, ns);
    if (t1 > start + L->period * (k + 1)) L->misses.fetch_add(1, std::memory_order_relaxed);
    L->ticks.fetch_add(1, std::memory_order_release);
  }
  const double zero[3] = {0, 0, 0};
  L->device.write(L->device.user, zero, zero);
}

}  // namespace

extern "C" {

vs_status vs_loop_create(vs_sim* sim, const vs_device* device, double rate_hz, vs_loop** out) {
  if (!out) return VS_ERR_INVALID_ARGUMENT;
  *out = nullptr;
  if (!sim || !device || !device->read || !device->write || !(rate_hz > 0) || !(rate_hz <= 100000))
    return VS_ERR_INVALID_ARGUMENT;
  vs_loop* L = new (std::nothrow) vs_loop();
  if (!L) return VS_ERR_INVALID_ARGUMENT;
  L->sim = sim;
  L->device = *device;
  L->period = std::chrono::nanoseconds(int64_t(1e9 / rate_hz));
  *out = L;
  return VS_OK;
}

vs_status vs_loop_start(vs_loop* L) {
  if (!L || L->running.load()) return VS_ERR_INVALID_ARGUMENT;
  L->running.store(true, std::memory_order_release);
  try {
    L->thread = std::thread(run, L);
  } catch (...) {
    L->running.store(false);
    return VS_ERR_INVALID_ARGUMENT;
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
  s.misses = L->misses.load(std::memory_order_relaxed);
  s.updates = L->updates.load(std::memory_order_relaxed);
  s.read_failures = L->read_failures.load(std::memory_order_relaxed);
  s.max_tick_us = double(L->max_tick_ns.load(std::memory_order_relaxed)) / 1000;
  s.mean_tick_us =
      s.ticks ? double(L->sum_tick_ns.load(std::memory_order_relaxed)) / 1000 / double(s.ticks) : 0;
  s.max_period_us = double(L->max_period_ns.load(std::memory_order_relaxed)) / 1000;
  return s;
}

vs_status vs_loop_latest(vs_loop* L, vs_sim_output* out) {
  if (!L || !out) return VS_ERR_INVALID_ARGUMENT;
  L->latest.take();
  *out = L->latest.read_slot();
  return VS_OK;
}

}  // extern "C"

// One shell against several voxmaps per tick, the hierarchy's subtrees shared out among threads
// (voxshell/contact_pool.h).
#include "voxshell/contact_pool.h"

#include <atomic>
#include <cstring>
#include <new>
#include <thread>
#include <vector>

struct vs_contact_pool {
  const vs_pointshell* shell = nullptr;
  uint32_t threads = 1;
  std::vector<std::thread> workers;
  std::vector<std::vector<uint32_t>> share;  // [thread] -> subtree roots
  std::vector<vs_contact_result> parts;      // [thread * VS_CONTACT_POOL_MAX_VOXMAPS + map]
  std::vector<uint8_t> failed;               // [thread]: a subtree call of the posted run failed
  // The posted run.
  const vs_voxmap* maps[VS_CONTACT_POOL_MAX_VOXMAPS] = {};
  vs_pose rel[VS_CONTACT_POOL_MAX_VOXMAPS] = {};
  uint32_t count = 0;
  vs_contact_params params{};
  std::atomic<uint64_t> epoch{0};
  std::atomic<uint32_t> done{0};
  std::atomic<bool> quit{false};
};

namespace {

// Thread w's share of the posted run.
void work(vs_contact_pool* P, size_t w) {
  P->failed[w] = 0;
  for (uint32_t m = 0; m < P->count; ++m) {
    vs_contact_result& sum = P->parts[w * VS_CONTACT_POOL_MAX_VOXMAPS + m];
    std::memset(&sum, 0, sizeof sum);
    if (!P->maps[m]) continue;
    const std::vector<uint32_t>& share = P->share[w];
    const bool reverse = P->params.flags & VS_CONTACT_REVERSE;  // the subtrees too, last to first
    for (size_t i = 0; i < share.size(); ++i) {
      const uint32_t node = share[reverse ? share.size() - 1 - i : i];
      vs_contact_result r;
      if (vs_contact_subtree(P->maps[m], P->shell, node, &P->rel[m], &P->params, &r) != VS_OK)
        P->failed[w] = 1;
      vs_contact_accumulate(&sum, &r);
    }
  }
}

void worker(vs_contact_pool* P, size_t w) {
  uint64_t seen = 0;
  while (true) {
    uint64_t now;
    while ((now = P->epoch.load(std::memory_order_acquire)) == seen) {
      if (P->quit.load(std::memory_order_relaxed)) return;
      std::this_thread::yield();
    }
    if (P->quit.load(std::memory_order_relaxed)) return;
    seen = now;
    work(P, w);
    P->done.fetch_add(1, std::memory_order_acq_rel);
  }
}

void stop(vs_contact_pool* P) {
  P->quit.store(true, std::memory_order_relaxed);
  P->epoch.fetch_add(1, std::memory_order_release);
  for (auto& t : P->workers) t.join();
  P->workers.clear();
}

}  // namespace

vs_status vs_contact_pool_create(const vs_pointshell* shell, uint32_t threads, vs_contact_pool** out) {
  if (out) *out = nullptr;
  if (!shell || !out || threads < 1 || threads > 256) return VS_ERR_INVALID_ARGUMENT;
  vs_contact_pool* P = new (std::nothrow) vs_contact_pool();
  if (!P) return VS_ERR_OUT_OF_MEMORY;
  try {
    P->shell = shell;
    P->threads = threads;
    // Subtree roots: at least 8 T where the hierarchy has that many, dealt out round-robin.
    std::vector<uint32_t> level(vs_pointshell_subtrees(shell, 8 * threads, nullptr, 0));
    vs_pointshell_subtrees(shell, 8 * threads, level.data(), uint32_t(level.size()));
    P->share.resize(threads);
    for (size_t i = 0; i < level.size(); ++i) P->share[i % threads].push_back(level[i]);
    P->parts.resize(size_t(threads) * VS_CONTACT_POOL_MAX_VOXMAPS);
    P->failed.assign(threads, 0);
    for (size_t w = 1; w < threads; ++w) P->workers.emplace_back(worker, P, w);
  } catch (const std::bad_alloc&) {
    stop(P);
    delete P;
    return VS_ERR_OUT_OF_MEMORY;
  } catch (...) {  // std::system_error: a worker thread could not start
    stop(P);
    delete P;
    return VS_ERR_SYSTEM;
  }
  *out = P;
  return VS_OK;
}

void vs_contact_pool_destroy(vs_contact_pool* pool) {
  if (!pool) return;
  stop(pool);
  delete pool;
}

uint32_t vs_contact_pool_threads(const vs_contact_pool* pool) {
  return pool ? pool->threads : 0;
}

vs_status vs_contact_pool_run(vs_contact_pool* P, const vs_voxmap* const* maps, const vs_pose* shell_in_map,
                              uint32_t count, const vs_contact_params* params, vs_contact_result* out) {
  if (!P || !maps || !shell_in_map || !params || !out || count > VS_CONTACT_POOL_MAX_VOXMAPS)
    return VS_ERR_INVALID_ARGUMENT;
  std::memset(out, 0, sizeof(vs_contact_result) * count);
  if (params->point_budget != 0) return VS_ERR_INVALID_ARGUMENT;
  P->count = count;
  P->params = *params;
  for (uint32_t m = 0; m < count; ++m) {
    P->maps[m] = maps[m];
    if (maps[m]) P->rel[m] = shell_in_map[m];
  }
  // Post, take share 0, wait for the others: atomics only.
  P->done.store(0, std::memory_order_relaxed);
  P->epoch.fetch_add(1, std::memory_order_acq_rel);
  work(P, 0);
  const uint32_t others = uint32_t(P->workers.size());
  while (P->done.load(std::memory_order_acquire) < others) {
  }
  for (uint8_t f : P->failed)
    if (f) return VS_ERR_INVALID_ARGUMENT;
  for (uint32_t m = 0; m < count; ++m)
    for (uint32_t w = 0; w <= others; ++w)
      vs_contact_accumulate(&out[m], &P->parts[w * VS_CONTACT_POOL_MAX_VOXMAPS + m]);
  return VS_OK;
}

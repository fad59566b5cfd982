/* voxshell runtime: one point shell against several voxmaps per tick, its hierarchy shared out among threads.
 *
 * The pool owns T - 1 worker threads; the caller's thread is the T-th. The shell's hierarchy is cut into at
 * least 8 T disjoint subtrees (where it has that many), dealt out round-robin; a run posts the tick,
 * evaluates share 0 itself (vs_contact_subtree), waits for the workers and sums each voxmap's parts. The sum
 * equals vs_contact_pair()'s to rounding (the order of the additions differs).
 *
 * Contracts
 * - Threads: the workers spin on an atomic tick counter (yielding the CPU to other runnable threads) between
 *   runs, so a run never waits on a sleeping thread; they cost CPU while the pool exists. Give T no larger
 *   than the cores the haptic side may use.
 * - vs_contact_pool_run: no allocation, locking, exceptions or logging; one caller at a time (not reentrant);
 *   the shell, voxmaps and poses are only read, and must stay valid during the call.
 * - The point budget (vs_contact_params.point_budget) is a whole-shell walk: a run with a budget is refused
 *   (VS_ERR_INVALID_ARGUMENT); call vs_contact_pair() for it.
 */
#ifndef VOXSHELL_CONTACT_POOL_H
#define VOXSHELL_CONTACT_POOL_H

#include <stdint.h>

#include "voxshell/contact.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VS_CONTACT_POOL_MAX_VOXMAPS 16

typedef struct vs_contact_pool vs_contact_pool;

/* A pool of `threads` (1 to 256; 1: the caller alone, no worker) for `shell`, which must outlive it.
 * VS_ERR_INVALID_ARGUMENT for a null shell or output or a thread count out of range, or when the threads
 * cannot be started. */
VS_API vs_status vs_contact_pool_create(const vs_pointshell* shell, uint32_t threads, vs_contact_pool** out);
/* Stops and joins the workers. Null is ignored. */
VS_API void vs_contact_pool_destroy(vs_contact_pool* pool);
VS_API uint32_t vs_contact_pool_threads(const vs_contact_pool* pool);

/* The shell against maps[m] at shell_in_map[m] (the shell's frame in map m's frame), m < count <=
 * VS_CONTACT_POOL_MAX_VOXMAPS; a null maps[m] is skipped (out[m] zeroed). out[m]: the result in map m's
 * frame, as vs_contact_pair() gives it. Returns VS_OK, or VS_ERR_INVALID_ARGUMENT (null arguments, count out
 * of range, a point budget, or a subtree call that refused its arguments: then every out[m] is zeroed). */
VS_API vs_status vs_contact_pool_run(vs_contact_pool* pool, const vs_voxmap* const* maps,
                                     const vs_pose* shell_in_map, uint32_t count,
                                     const vs_contact_params* params, vs_contact_result* out);

#ifdef __cplusplus
}
#endif

#endif

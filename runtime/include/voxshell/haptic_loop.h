/* voxshell runtime: the haptic loop, a thread that runs vs_sim_tick() at a fixed rate (default 1000 Hz)
 * between a device's read and write (lecture: the 1 kHz rule; "intermediate representation" between the
 * application and the haptic thread).
 *
 * - Timing: ticks are scheduled on a steady clock at multiples of the period from the start (no drift); a
 * tick that ends after its deadline (the next tick's start) counts as a miss. Periods and tick times are
 * measured.
 * - Scene changes: the application publishes voxmap poses and active flags with vs_loop_publish(); the loop
 * picks up the latest complete set at the start of a tick through a lock-free triple buffer: neither side
 * ever waits for the other, and a tick never sees half an update.
 * - Device, impedance style: read gives the handle's state (pose and velocities, SI, world frame), write
 * takes the wrench to render; a read that fails (returns non-zero) renders zero for that tick. Admittance
 * style: read_wrench gives the user's force and torque on the handle, write_pose takes the state to command
 * the device to (the sim's virtual handle, config.handle). The callbacks run on the loop's thread, must not
 *   block, and get the user pointer. Limits (force, torque, stiffness, force rate, workspace) are the sim's.
 * - The per-tick path does not allocate, lock, throw or log. vs_loop_create allocates; start, stop and
 * destroy are for the application thread; vs_loop_publish and vs_loop_stats may be called from any one
 * application thread while the loop runs.
 */
#ifndef VOXSHELL_HAPTIC_LOOP_H
#define VOXSHELL_HAPTIC_LOOP_H

#include <stdint.h>

#include "voxshell/simulation.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vs_device_style {
  VS_DEVICE_IMPEDANCE = 0, /* the device reports the handle's pose and velocities, renders a wrench */
  VS_DEVICE_ADMITTANCE = 1 /* the device reports the user's wrench, is commanded to a pose */
} vs_device_style;

typedef struct vs_device {
  void* user;
  /* Impedance style. */
  int (*read)(void* user, vs_body_state* handle);                           /* 0: ok */
  void (*write)(void* user, const double force[3], const double torque[3]); /* the wrench to render */
  uint32_t style;                                                           /* vs_device_style */
  uint32_t reserved;
  /* Admittance style (vs_sim_tick_admittance): the user's force and torque on the handle in (0: ok; else the
   * user lets go this tick), the handle's state to command the device to out. */
  int (*read_wrench)(void* user, double force[3], double torque[3]);
  void (*write_pose)(void* user, const vs_body_state* handle);
} vs_device;

/* What the application changes while the loop runs: per voxmap of the simulation (in the order added). */
typedef struct vs_scene_update {
  uint32_t count;                      /* voxmaps described, <= VS_SIM_MAX_VOXMAPS */
  uint32_t active[VS_SIM_MAX_VOXMAPS]; /* 0: ignored this tick */
  vs_pose poses[VS_SIM_MAX_VOXMAPS];
} vs_scene_update;

typedef struct vs_loop_stats {
  uint64_t ticks;
  uint32_t realtime; /* 1: the thread got the real-time priority asked for */
  uint32_t reserved;
  uint64_t misses;  /* ticks that ended after their deadline */
  uint64_t dropped; /* ticks not run (vs_loop_options.drop_missed) */
  uint64_t updates; /* scene updates taken */
  uint64_t read_failures;
  double max_tick_us; /* compute time of the slowest tick */
  double mean_tick_us;
  double max_period_us;                          /* largest time between two tick starts */
  double p50_tick_us, p99_tick_us, p999_tick_us; /* tick compute time percentiles (bins about 2 % wide) */
  /* Misses whose own tick took longer than a period: the scene is too heavy for the rate, or the thread was
   * held off during the tick. The other misses started too late to finish in time: the thread was held off
   * before the tick, or it was catching up on the ticks a stall passed (drop_missed 0). */
  uint64_t overruns;
} vs_loop_stats;

/* How the loop's thread is scheduled (set before vs_loop_start). Haptic loops usually run at a real-time
 * priority, pinned to a core, and spin the last stretch to each tick: a plain sleep wakes tens of
 * microseconds late, and a time-shared thread can be held off for milliseconds. */
typedef struct vs_loop_options {
  int32_t
      priority; /* 1..99: SCHED_FIFO at this priority (Linux, needs CAP_SYS_NICE); 0: as created (default) */
  uint32_t spin_us; /* wake this long before each tick and spin to its start (default 200; 0: sleep only) */
  int32_t cpu;      /* >= 0: pin the thread to this CPU; -1: any (default) */
  /* After a tick that overran (the machine held the thread off, say): 0 runs the ticks that fell due
   * meanwhile back to back, so the simulation keeps wall-clock time (default); 1 drops them and goes on at
   * the next tick boundary, so the device gets no burst of updates (the simulation then lags wall-clock time
   * by the dropped ticks; stats.dropped counts them). */
  uint32_t drop_missed;
} vs_loop_options;

typedef struct vs_loop vs_loop;

/* sim and device must outlive the loop; rate_hz in (0, 100000]. */
VS_API vs_status vs_loop_create(vs_sim* sim, const vs_device* device, double rate_hz, vs_loop** out);
VS_API vs_status vs_loop_set_options(vs_loop* loop, const vs_loop_options* options);
/* Starts the thread: VS_ERR_INVALID_ARGUMENT if it runs already, VS_ERR_SYSTEM if it could not start. */
VS_API vs_status vs_loop_start(vs_loop* loop);
/* Stops and joins the thread; the device gets a zero wrench last. */
VS_API void vs_loop_stop(vs_loop* loop);
/* Stops first if needed. */
VS_API void vs_loop_destroy(vs_loop* loop);
VS_API vs_status vs_loop_publish(vs_loop* loop, const vs_scene_update* update);
VS_API vs_loop_stats vs_loop_get_stats(const vs_loop* loop);
/* The latest simulation output (copied at the end of each tick through the same kind of triple buffer). */
VS_API vs_status vs_loop_latest(vs_loop* loop, vs_sim_output* out);

#ifdef __cplusplus
}
#endif

#endif /* VOXSHELL_HAPTIC_LOOP_H */

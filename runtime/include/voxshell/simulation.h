/* voxshell runtime: one haptic tick of the Voxmap-PointShell method (lecture "Overall Algorithm"): contacts
 * of the held object's point shell against the static voxmaps, the object's motion under contact and
 * coupling, and the wrench the device should render.
 *
 * Per tick (dt fixed):
 *   1. contacts: for every static voxmap, vs_contact_pair() of the shell at the object's pose;
 *   2. total wrench on the object: F = F_coupling + (1/N) sum F_i, N the shell's point count (torques alike),
 *      so the contact stiffness k_v is that of the whole shell pressed in;
 *   3. the object moves one step (vs_body_step);
 *   4. the coupling to the handle is evaluated at the new state; the device output is its negation, clamped
 * to the device's force and torque limits and rate-limited (at most max_force_rate N/s of change). Any
 * non-finite input or state zeroes the output and sets the error flag until vs_sim_reset(); the device never
 * gets a NaN or a force above its limit.
 *
 * Contracts: SI units; the world frame is the voxmaps' common frame (each voxmap has a pose in it).
 * vs_sim_create allocates; vs_sim_tick does not allocate, lock, throw or log. One vs_sim is used by one
 * thread at a time; the voxmaps and the shell it views must outlive it.
 */
#ifndef VOXSHELL_SIMULATION_H
#define VOXSHELL_SIMULATION_H

#include <stdint.h>

#include "voxshell/contact.h"
#include "voxshell/dynamics.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VS_SIM_MAX_VOXMAPS 16

typedef struct vs_device_limits {
  double max_force;      /* N */
  double max_torque;     /* N m */
  double max_stiffness;  /* N/m: the largest spring the device renders stably at its rate */
  double max_force_rate; /* N/s: the largest change of the output per second (0: unlimited) */
  /* Workspace (as CHAI3D's cGenericHapticDevice describes one): a sphere of this radius (m) about
   * workspace_center in the world; 0: unbounded. A handle outside it is brought back to its surface
   * (flagged). */
  double workspace_radius;
  double workspace_center[3];
} vs_device_limits;

/* Admittance-style devices (the device measures the user's wrench and is commanded to a pose): the handle is
 * a virtual rigid body, M a + B v = F_user + F_reaction (rotation alike), that the user's wrench and the
 * coupling's reaction move. B damps the handle against the world: without it a handle pushed onto a
 * frictionless obstacle would bounce and drift forever. Explicit in B: B dt / mass < 2 (checked). */
typedef struct vs_handle_body {
  double mass;            /* kg, > 0 */
  double inertia;         /* kg m^2, > 0: about every axis */
  double damping;         /* N s/m, >= 0 */
  double angular_damping; /* N m s/rad, >= 0 */
} vs_handle_body;

typedef struct vs_sim_config {
  double dt;                /* s, e.g. 0.001 */
  double contact_stiffness; /* k_v, N/m for the whole shell (see the 1/N above) */
  uint32_t depth_mode;      /* vs_depth_mode */
  uint32_t point_budget;    /* per voxmap per tick, vs_contact_params.point_budget (0: every point) */
  vs_device_limits limits;
  vs_coupling coupling;  /* all zero: vs_coupling_defaults() from the limits and the body */
  vs_handle_body handle; /* admittance style only (vs_sim_tick_admittance); zero otherwise */
  /* Threads for the contacts of one tick, the ticking thread included (0 or 1: that thread alone). The others
   * are created with the sim and spin between ticks (no sleeping, no locks): give them cores of their own.
   * With a point budget the contacts run on the ticking thread alone. */
  uint32_t threads;
  uint32_t kernel; /* vs_contact_params.kernel: VS_KERNEL_AUTO (0), or a kernel forced, for measurements */
} vs_sim_config;

typedef struct vs_sim_output {
  double force[3], torque[3]; /* to render on the handle, world frame, clamped */
  double contact_force[3];    /* (1/N) sum F_i on the object */
  double contact_torque[3];
  vs_body_state object; /* after the step */
  vs_body_state handle; /* the handle this tick used (admittance: the pose to command the device to) */
  uint32_t contacts;    /* shell points in contact, over all voxmaps */
  uint32_t clamped;     /* 1 if the output was limited this tick */
  uint32_t error;       /* 1 once a non-finite value was seen (output zero until reset) */
  uint32_t represented; /* points stood in for by representatives under the point budget */
  double max_depth;
} vs_sim_output;

typedef struct vs_sim vs_sim;

/* The shell's mass properties give the body (mass, inertia rotated into the shell's frame is the body frame:
 * the object's pose is that of the shell's frame, placed so that its center of mass is at object.p). */
/* A zero coupling takes vs_coupling_defaults() at the device's max_stiffness, capped at a natural frequency
 * of 1/(2 dt) for the body. The coupling with the contacts at their stiffest must pass vs_coupling_stable()
 * at dt; a configuration that does not is refused with VS_ERR_UNSTABLE (lower contact_stiffness, the
 * coupling, or dt). */
VS_API vs_status vs_sim_create(const vs_sim_config* config, const vs_pointshell* shell, vs_sim** out);
VS_API void vs_sim_destroy(vs_sim* sim);

/* Adds a static voxmap at a pose in the world (at most VS_SIM_MAX_VOXMAPS). Not during a tick. */
VS_API vs_status vs_sim_add_voxmap(vs_sim* sim, const vs_voxmap* map, const vs_pose* pose);

/* Moves voxmap `index` (in the order added) and switches it on or off. Not during a tick. */
VS_API vs_status vs_sim_set_voxmap(vs_sim* sim, uint32_t index, const vs_pose* pose, uint32_t active);

/* Places the object: its shell frame at `pose` in the world, at rest; clears the error flag. */
VS_API vs_status vs_sim_reset(vs_sim* sim, const vs_pose* shell_pose);

/* One tick: the handle's state (pose of the shell frame the user holds, and its velocities) in, the wrench to
 * render out. */
VS_API vs_status vs_sim_tick(vs_sim* sim, const vs_body_state* handle, vs_sim_output* out);

/* One tick for an admittance-style device: the user's force and torque on the handle (world frame, SI) in;
 * the virtual handle moves under them and the coupling's reaction (one semi-implicit step, kept inside the
 * workspace), then the tick runs as vs_sim_tick() with that handle. out->handle is the pose and velocity to
 * command the device to; out->force and out->torque are the reaction the handle felt. Needs config.handle
 * (VS_ERR_INVALID_ARGUMENT without it; vs_sim_create refuses a handle that is not a valid, stably damped
 * body). */
VS_API vs_status vs_sim_tick_admittance(vs_sim* sim, const double user_force[3], const double user_torque[3],
                                        vs_sim_output* out);

/* The coupling in use (defaults resolved). */
VS_API vs_coupling vs_sim_coupling(const vs_sim* sim);

#ifdef __cplusplus
}
#endif

#endif /* VOXSHELL_SIMULATION_H */

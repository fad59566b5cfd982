/* voxshell runtime: Voxmap-PointShell contact forces between one point shell and one voxmap.
 *
 * The force on one point (McNeely, Puterbaugh & Troy 1999; the lecture's "The Force Acting on one Point").
 * The shell point P_i, with inward unit normal n_i, is carried by the shell's pose into the voxmap's frame.
 * Its depth d_i (positive inside the obstacle) is, in nearest mode,
 *
 *     d_i = depth(c) + (c - P_i) . n_i
 *
 * with c the center of the voxel that holds P_i and depth(c) the value stored there: the depth of the plane
 * through c normal to n_i, so that moving P_i along -n_i adds depth continuously within the voxel. In
 * trilinear mode d_i is the trilinear interpolation of the stored depths at P_i (continuous everywhere).
 * A point with d_i > 0 is in contact and contributes
 *
 *     F_i = k d_i n_i,      M_i = (P_i - C) x F_i
 *
 * with C the shell's center of mass (voxmap frame); the result is their sums. Depth saturates at the voxmap's
 * stored band: it never grows past what the file holds. Points outside the grid, and in the far exterior,
 * contribute nothing.
 *
 * Contracts
 * - Units: SI when the files are (metres, newtons, N/m for k); frames: the result is in the voxmap's frame.
 * - A pose maps the shell's local frame into the voxmap's: x_map = R(q) x_local + p, q = (w, x, y, z) a unit
 *   quaternion (normalised here; a zero or non-finite pose is VS_ERR_INVALID_ARGUMENT).
 * - Clusters of the shell's hierarchy whose bounding sphere stays clear of the obstacle are skipped whole.
 * - Point budget (time-critical evaluation): when the clusters near the obstacle hold more points than
 *   params->point_budget, evaluation stops at the deepest level of the hierarchy that fits: each cluster
 * reached there is represented by its representative point with weight count (F = count k d n), and the
 * points above it that are evaluated one by one are the small clusters met on the way. The hierarchy is
 * coarse to fine, so a larger budget refines the answer; `represented` says how many points were stood in
 * for. The counting pass costs one more culling walk (no point reads).
 * - Kernels (params->kernel): a SIMD kernel evaluates the points 16 at a time where the CPU has one
 *   (vs_cpu_isa(); float arithmetic, depths within about 1e-5 voxel of the scalar kernel), else the portable
 *   scalar kernel does (double). With the shell's compact blocks attached (vs_pointshell_attach_blocks) the
 *   SIMD kernel reads their 16-bit rounding of the points instead (see vs_pointshell_block); with the
 *   voxmap's bricks attached (vs_voxmap_attach_bricks), the same values in an order that a surface touches
 *   fewer cache lines and pages of: for a large voxmap the two together halve a tick. Flip
 *   VS_CONTACT_REVERSE every tick too. With the voxmap's clearance attached (vs_voxmap_attach_clearance) the
 *   walk also skips clusters in the grid's far exterior that are larger than the stored band.
 * - Cost: O(points read), plus the culling walk over the hierarchy's clusters near the obstacle.
 * - No allocation, locking, exceptions or logging; reentrant; the voxmap and shell views are only read.
 */
#ifndef VOXSHELL_CONTACT_H
#define VOXSHELL_CONTACT_H

#include <stdint.h>

#include "voxshell/pointshell.h"
#include "voxshell/voxmap.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vs_depth_mode { VS_DEPTH_NEAREST = 0, VS_DEPTH_TRILINEAR = 1 } vs_depth_mode;

typedef struct vs_pose {
  double p[3]; /* translation, voxmap units */
  double q[4]; /* rotation, unit quaternion w, x, y, z */
} vs_pose;

/* vs_contact_params.flags */
enum {
  /* Visit the shell's points last to first. The result is the same up to the rounding of the sums' order. A
   * caller that evaluates the same shell tick after tick should flip it every tick: each tick then begins
   * with the points and voxels the previous one read last, still in the core's caches (which pays when they
   * exceed the second-level cache). vs_sim does; a pool run with it also takes each thread's subtrees last to
   * first. */
  VS_CONTACT_REVERSE = 1u
};

typedef enum vs_contact_kernel_kind {
  VS_KERNEL_AUTO = 0,   /* the widest the CPU runs (the default) */
  VS_KERNEL_SCALAR = 1, /* portable, double precision */
  VS_KERNEL_SIMD = 2    /* the SIMD kernel when the CPU has one (vs_cpu_isa()); else as AUTO */
} vs_contact_kernel_kind;

typedef struct vs_contact_params {
  double stiffness;      /* k, force per unit depth per point (N/m) */
  uint32_t depth_mode;   /* vs_depth_mode */
  uint32_t point_budget; /* 0: every point; else at most about this many point reads (see below) */
  uint32_t flags;        /* VS_CONTACT_* bits, 0 for none; other bits are VS_ERR_INVALID_ARGUMENT */
  uint32_t kernel;       /* vs_contact_kernel_kind (0: VS_KERNEL_AUTO); others are VS_ERR_INVALID_ARGUMENT */
} vs_contact_params;

typedef struct vs_contact_result {
  double force[3];           /* sum of k d_i n_i over points with d_i > 0 */
  double torque[3];          /* sum of (P_i - C) x F_i */
  double max_depth;          /* largest d_i (0 without contact) */
  uint32_t contacts;         /* points with d_i > 0 */
  uint32_t evaluated;        /* points whose depth was read */
  uint32_t skipped_clusters; /* hierarchy clusters skipped as clear of the obstacle */
  uint32_t represented;      /* points not read one by one under the budget: their clusters' representatives
                                stood in for them (weighted by the clusters' point counts) */
} vs_contact_result;

/* The contact wrench of `shell` at pose `shell_in_map` against `map`. Returns VS_OK, or
 * VS_ERR_INVALID_ARGUMENT (null pointers, a non-finite or zero pose, non-finite or negative stiffness, an
 * unknown depth mode or flag), with *out zeroed. */
VS_API vs_status vs_contact_pair(const vs_voxmap* map, const vs_pointshell* shell,
                                 const vs_pose* shell_in_map, const vs_contact_params* params,
                                 vs_contact_result* out);

/* The same for the cluster `node` of the shell's hierarchy and everything under it: disjoint subtrees (say
 * the nodes of one level, shared out among threads) together give vs_contact_pair()'s result, summed with
 * vs_contact_accumulate(). Reentrant: threads may evaluate different subtrees of one shell at once. */
VS_API vs_status vs_contact_subtree(const vs_voxmap* map, const vs_pointshell* shell, uint32_t node,
                                    const vs_pose* shell_in_map, const vs_contact_params* params,
                                    vs_contact_result* out);

/* sum += part: forces, torques and counts added, max_depth the larger. */
VS_API void vs_contact_accumulate(vs_contact_result* sum, const vs_contact_result* part);

/* One pair with both objects posed in a common world frame: the shell's frame at shell_pose, the voxmap's at
 * map_pose. Force and torque (about the shell's center of mass) in the world frame. */
VS_API vs_status vs_contact_posed(const vs_voxmap* map, const vs_pose* map_pose, const vs_pointshell* shell,
                                  const vs_pose* shell_pose, const vs_contact_params* params,
                                  vs_contact_result* out);

/* A scene: every shell against every voxmap, all posed in the world. per_shell[s] (shell_count entries,
 * caller owned) receives the sum over voxmaps of the wrench on shell s, world frame, torque about its center
 * of mass. A pair whose shell's bounding sphere misses the voxmap's grid box is culled before any point is
 * read, and counted in *culled_pairs (may be null). A dynamic object that is both a shell and a voxmap must
 * not be paired with itself: give it as a shell and leave its own voxmap out of that call. Allocation-free,
 * reentrant. */
VS_API vs_status vs_contact_scene(const vs_voxmap* const* maps, const vs_pose* map_poses, uint32_t map_count,
                                  const vs_pointshell* const* shells, const vs_pose* shell_poses,
                                  uint32_t shell_count, const vs_contact_params* params,
                                  vs_contact_result* per_shell, uint32_t* culled_pairs);

/* The kernel a call with these params evaluates this shell against this voxmap with: VS_KERNEL_SCALAR or
 * VS_KERNEL_SIMD (SIMD needs a CPU with one, fewer than 2^31 voxels, and bricks, when attached, that it can
 * index). O(1). */
VS_API uint32_t vs_contact_kernel_for(const vs_voxmap* map, const vs_pointshell* shell,
                                      const vs_contact_params* params);

/* x_out = R(q) x + p for the pose's unit quaternion (q normalised here), and the rotation alone: for a
 * driver's own frames, with the rotation the contact functions use. VS_ERR_INVALID_ARGUMENT (outputs zeroed)
 * for a null pointer or a zero or non-finite quaternion. */
VS_API vs_status vs_pose_apply(const vs_pose* pose, const double x[3], double x_out[3]);
VS_API vs_status vs_pose_rotate(const vs_pose* pose, const double v[3], double v_out[3]);

#ifdef __cplusplus
}
#endif

#endif /* VOXSHELL_CONTACT_H */

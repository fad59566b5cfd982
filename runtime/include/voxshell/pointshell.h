/* voxshell runtime: read-only access to a compact point-shell (.vps) file.
 *
 * The point shell is the dynamic half of the Voxmap-PointShell method (McNeely, Puterbaugh & Troy, SIGGRAPH
 * 1999): points on the surface of the object the user holds, each with the inward unit normal along which a
 * penetrating point is pushed (F_i = k * d_i * n_i), the object's mass properties for rigid-body dynamics,
 * and a hierarchy of bounding spheres over the points.
 *
 * Contracts
 * - Frame and units: points, normals, the center of mass and the inertia tensor are in the object's local
 * frame, the coordinates of the source mesh, in its units (SI metres and kilograms when the mesh was in
 * metres and the density in kg/m^3). The inertia tensor is about the center of mass: I = integral of (|r|^2 E
 * - r r^T) dm.
 * - Normals point into the object. A point on a sharp edge or corner carries the normal of the face it was
 *   sampled from, never an average, so its force cannot flip direction as the object moves.
 * - Hierarchy: nodes[0] is the root; the children of a node are nodes[first_child .. first_child +
 * child_count), always after it, so the array runs coarse to fine. A node's points are points[first .. first
 * + count); its sphere contains them; `representative` is the point nearest the cluster's centroid, which may
 * stand in for the whole cluster (weighted by count) under a point budget. A leaf has child_count 0.
 * - Memory: the caller owns the file bytes (read or memory-mapped, at least 4-byte aligned, on a
 * little-endian host) and keeps them alive and unchanged while the vs_pointshell that views them is used.
 * Nothing here allocates, locks, throws or logs; one vs_pointshell may be read from any number of threads at
 * once.
 * - The file format is specified in formats/VPS_SPEC.md.
 */
#ifndef VOXSHELL_POINTSHELL_H
#define VOXSHELL_POINTSHELL_H

#include <stddef.h>
#include <stdint.h>

#include "voxshell/voxmap.h" /* VS_VERIFY_PAYLOAD, vs_xxh64 */

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vs_sampling { VS_SAMPLING_VOXEL = 0, VS_SAMPLING_POISSON = 1 } vs_sampling;

/* One cluster of the hierarchy, exactly as stored (48 bytes, little-endian). */
typedef struct vs_pointshell_node {
  float center[3];
  float radius;
  uint32_t first, count;             /* points[first .. first + count) */
  uint32_t first_child, child_count; /* nodes[first_child .. first_child + child_count); 0 children: a leaf */
  uint32_t representative;           /* a point index in [first, first + count) */
  uint32_t reserved[3];              /* 0 */
} vs_pointshell_node;

typedef struct vs_pointshell {
  uint32_t version;
  uint32_t point_count;
  uint32_t node_count;
  uint32_t method;      /* vs_sampling */
  uint32_t flags;       /* VS_VPS_FLAG_CLOSED_MESH (vps_layout.h): mass properties from the closed mesh */
  double spacing;       /* every surface point has a shell point within this distance */
  double coverage;      /* the largest gap measured when building (<= spacing) */
  double surface_error; /* the largest distance from a stored point to the mesh, measured */
  double bbox_min[3], bbox_max[3]; /* of the points */
  double mass, volume, density;
  double center_of_mass[3];
  double inertia[3][3];        /* about the center of mass */
  double principal_moments[3]; /* ascending */
  double principal_axes[3][3]; /* row r: the unit axis of principal_moments[r]; right-handed */
  uint64_t source_hash;        /* XXH64 of the source mesh file's bytes */
  const char* build_params;    /* JSON text, build_params_size bytes, not NUL-terminated */
  uint32_t build_params_size;
  const float* points;  /* 3 floats per point */
  const float* normals; /* 3 floats per point, unit, inward */
  const vs_pointshell_node* nodes;
  /* Optional, set by vs_pointshell_attach_blocks(): the kernel's compact layout (null after
   * vs_pointshell_open). */
  const struct vs_pointshell_block* blocks;
  uint32_t block_count; /* point_count / 16, rounded up */
  uint32_t reserved;
} vs_pointshell;

/* One block of the compact layout: points 16 b .. 16 b + 15 (lanes past point_count are zero), 208 bytes.
 * q = P - C (C the center of mass) is stored as q = origin + scale * q16, per block, so that it is within
 * scale / 2 (1 / 65534 of the block's extent) of the double-precision value; the unit normal as N = n16 /
 * 32767, within 1.6e-5 per component. */
typedef struct vs_pointshell_block {
  float origin[3];
  float scale;
  int16_t q16[3][16]; /* [axis][lane] */
  int16_t n16[3][16];
} vs_pointshell_block;

/* Validate a point shell held in data[0..size) and fill *out with a view into it. Always checked: the header
 * and the hierarchy (every index in range, children after their parent and covering its points;
 * VS_ERR_BAD_HEADER), and the payload (VS_ERR_BAD_PAYLOAD): points finite and inside the header's bounding
 * box, unit normals (within 1e-3), every hierarchy sphere bounding its points, the center of mass inside the
 * box and principal moments a positive mass can have, so that what opens never gives the kernels a NaN or an
 * unbounded force. O(points x hierarchy depth); VS_VERIFY_PAYLOAD also checks the payload checksum.
 * Returns VS_OK or the first problem found; *out is then zeroed. */
VS_API vs_status vs_pointshell_open(const void* data, size_t size, uint32_t flags, vs_pointshell* out);

/* Disjoint subtrees of the hierarchy that together hold every point, to share out among threads
 * (vs_contact_subtree): the clusters of the shallowest depth that has at least `at_least` of them, with the
 * leaves above that depth (or the deepest depth, if none has enough). Writes up to `capacity` node indices to
 * `nodes` and returns how many there are; capacity 0 only counts. O(nodes), no allocation. */
VS_API uint32_t vs_pointshell_subtrees(const vs_pointshell* shell, uint32_t at_least, uint32_t* nodes,
                                       uint32_t capacity);

/* The SIMD contact kernel's layout of a shell, built once in caller-owned memory: the points in blocks of 16
 * (vs_pointshell_block), 13 bytes a point instead of the file's 24, so that a shell of 100k points and the
 * voxels it touches come close to fitting a core's second-level cache from one tick to the next (a tick
 * streams its points from there rather than from the last level, at several times the bandwidth); with the
 * voxmap's bricks, a tick of a large shell takes about half the time of the files' layouts (the figures are
 * in benchmarks/RESULTS.md). O(points) to build. The price is the 16-bit rounding described at
 * vs_pointshell_block: depths within about 1e-4 of a voxel of the file's floats for blocks a few voxels
 * across. Not needed for correctness. vs_pointshell_blocks_size() gives the bytes to provide (alignment slack
 * included); vs_pointshell_attach_blocks() fills `memory` and points shell->blocks into it. The memory must
 * outlive every use of the shell. VS_ERR_INVALID_ARGUMENT for a too small `size`, and for points 1e30 or
 * more from the center of mass or normals longer than one (possible in a file opened without
 * VS_VERIFY_PAYLOAD). */
VS_API size_t vs_pointshell_blocks_size(const vs_pointshell* shell);
VS_API vs_status vs_pointshell_attach_blocks(vs_pointshell* shell, void* memory, size_t size);

#ifdef __cplusplus
}
#endif

#endif /* VOXSHELL_POINTSHELL_H */

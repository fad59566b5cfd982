/* voxshell runtime: read-only access to a compact voxmap (.vxm) file.
 *
 * The voxmap is the static half of the Voxmap-PointShell method (McNeely, Puterbaugh & Troy, SIGGRAPH 1999):
 * a regular grid whose voxels store the signed distance from their center to the obstacle's surface.
 *
 * Contracts
 * - Sign: positive inside the solid (penetration depth), negative outside, in the units of the source mesh
 *   (SI metres when the mesh was in metres). Values beyond the bands are clamped: inside to +band_in voxels,
 *   outside to -band_out voxels; a point outside the grid reads as value_min (the far exterior).
 * - Geometry: voxel (i,j,k) spans origin + [i,i+1]x[j,j+1]x[k,k+1] * voxel_size; its value is the signed
 * distance at its center origin + (i+0.5, j+0.5, k+0.5) * voxel_size. Values are stored x fastest, then y,
 * then z.
 * - Memory: the caller owns the file bytes (read or memory-mapped) and keeps them alive and unchanged while
 * the vs_voxmap that views them is used. Nothing here allocates, locks, throws or logs; all functions are
 *   reentrant, and one vs_voxmap may be read from any number of threads at once.
 * - The file format is specified in formats/VXM_SPEC.md.
 */
#ifndef VOXSHELL_VOXMAP_H
#define VOXSHELL_VOXMAP_H

#include <stddef.h>
#include <stdint.h>

#include "voxshell/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vs_encoding { VS_ENCODING_F32 = 0, VS_ENCODING_I16 = 1 } vs_encoding;
typedef enum vs_method {
  VS_METHOD_EXACT = 0,
  VS_METHOD_CHAMFER = 1,
  VS_METHOD_CHAMFER5 = 2,
  VS_METHOD_EDT = 3
} vs_method;
typedef enum vs_sign_mode { VS_SIGN_FLOOD = 0, VS_SIGN_WINDING = 1 } vs_sign_mode;
typedef enum vs_voxel_class {
  VS_VOXEL_EXTERIOR = 0,
  VS_VOXEL_SURFACE = 1,
  VS_VOXEL_INTERIOR = 2
} vs_voxel_class;

/* vs_voxmap_open flags */
#define VS_VERIFY_PAYLOAD 1u /* also hash the values and classes (linear in the file size) */

typedef struct vs_voxmap {
  uint32_t version;
  uint32_t dims[3];
  double origin[3];         /* minimum corner of voxel (0,0,0) */
  double voxel_size;        /* edge length, mesh units */
  uint32_t encoding;        /* vs_encoding */
  uint32_t method;          /* vs_method */
  uint32_t sign_mode;       /* vs_sign_mode */
  double band_in;           /* voxels; negative: the whole interior is stored */
  double band_out;          /* voxels */
  double value_scale;       /* i16: value = stored * value_scale; f32: 1 */
  double value_min;         /* the most negative value stored (far exterior), mesh units */
  double value_max;         /* the largest value stored, mesh units */
  uint64_t source_hash;     /* XXH64 of the source mesh file's bytes */
  uint64_t counts[3];       /* voxels per vs_voxel_class */
  uint64_t voxel_count;     /* dims[0]*dims[1]*dims[2] */
  const char* build_params; /* JSON text, build_params_size bytes, not NUL-terminated */
  uint32_t build_params_size;
  const unsigned char* values;  /* voxel_count values of the encoding, little-endian */
  const unsigned char* classes; /* 2 bits per voxel (vs_voxel_class), voxel v at bits 2*(v%4) of byte v/4 */
  /* Optional, set by vs_voxmap_attach_bricks(): the values in bricks of one cache line each, float (f32
   * voxmaps) or int16 (i16 voxmaps) as described there (null after vs_voxmap_open). */
  const void* bricks;
  /* Optional, set by vs_voxmap_attach_clearance(): per cell of VS_CLEARANCE_CELL^3 voxels, how far the
   * obstacle is, as described there (null after vs_voxmap_open). */
  const uint8_t* clearance;
  /* Set with bricks: how they hold the values (vs_encoding; int16 ones are value = stored * bricks_scale),
   * and the largest difference between a value as they hold it and as the file does, mesh units (0 unless
   * an f32 voxmap's bricks were rounded to int16 by vs_voxmap_attach_bricks_as). */
  uint32_t bricks_encoding;
  double bricks_scale;
  double bricks_error;
} vs_voxmap;

/* Validate a voxmap held in data[0..size) and fill *out with a view into it. Returns VS_OK or the first
 * problem found; *out is then zeroed. Beyond the header's fields and sections (VS_ERR_BAD_HEADER and the
 * others), every value must be finite and inside the header's [value_min, value_max], which the bands and the
 * grid bound, and every class code valid (VS_ERR_BAD_PAYLOAD): what opens never gives the kernels a NaN or an
 * unbounded depth. O(voxels), a few ns each; VS_VERIFY_PAYLOAD also hashes the payload. */
VS_API vs_status vs_voxmap_open(const void* data, size_t size, uint32_t flags, vs_voxmap* out);

/* The SIMD contact kernel's layout of a large voxmap, built once in caller-owned memory: the values in bricks
 * of one 64-byte cache line, x fastest inside a brick, and 4 x 4 x 4 bricks (x fastest) in a tile of 4 KiB,
 * one page; tiles x fastest, then y, then z, padded with value_min. An f32 voxmap's bricks hold 4 x 2 x 2
 * floats (tiles of 16 x 8 x 8 voxels); an i16 voxmap's 4 x 4 x 2 of its stored int16 values (value = stored *
 * value_scale, as in the file; tiles of 16 x 16 x 8), so that a surface touches about a third fewer lines. A
 * point's voxel and its neighbours, and the eight corners of a trilinear lookup, then mostly share a cache
 * line, and a surface touches few pages (few TLB entries); with the plain layout they sit in rows and planes
 * far apart in memory. It pays for grids larger than a core's second-level cache. O(voxels) to build.
 * vs_voxmap_bricks_size() gives the bytes to provide (page-alignment slack included), 0 for a grid whose
 * bricks the kernel cannot index (2^31 values or more in them; or, along y or z, more than 2^19 voxels or
 * than 32767 tiles from one 16 voxels to the next: an i16 voxmap of more than about 2,900 x 2,900 voxels in x
 * and y, an f32 one of more than about 1,450 x 1,450); vs_voxmap_attach_bricks() fills `memory` and points
 * map->bricks into it, or refuses such a grid (VS_ERR_INVALID_ARGUMENT; the kernel then reads the plain
 * layout). The memory must outlive every use of the map. */
VS_API size_t vs_voxmap_bricks_size(const vs_voxmap* map);
VS_API vs_status vs_voxmap_attach_bricks(vs_voxmap* map, void* memory, size_t size);

/* The same with the bricks' encoding chosen: the voxmap's own (as above), or VS_ENCODING_I16 for an f32
 * voxmap, whose values the bricks then hold rounded to int16 codes of the scale the i16 file encoding would
 * use (the largest magnitude at code 32767): 32 voxels a cache line instead of 16, so that a surface touches
 * about a third fewer lines, for a rounding of up to one code, map->bricks_error (a code is 1/32767 of the
 * largest stored magnitude; the nearest mode's own step between voxels is up to one voxel). O(voxels) to
 * build.
 * The kernels read the bricks; the walk and the scalar kernel read the file's values. A value above the far
 * exterior stays above its code, so the same points are evaluated. VS_ERR_INVALID_ARGUMENT for f32 bricks of
 * an i16 voxmap and for a header whose values no code can hold. vs_voxmap_bricks_size_as() gives the bytes
 * to provide for that encoding. */
VS_API size_t vs_voxmap_bricks_size_as(const vs_voxmap* map, vs_encoding bricks);
VS_API vs_status vs_voxmap_attach_bricks_as(vs_voxmap* map, vs_encoding bricks, void* memory, size_t size);

/* The contact walk's coarse map of the grid's far exterior, built once in caller-owned memory (one byte per
 * cell of VS_CLEARANCE_CELL^3 voxels, cells x fastest): per cell the chessboard distance, in cells and at
 * most 255, to the nearest cell with a voxel above the far exterior (a value the kernels read as contact or
 * proximity). The field stores no distance beyond its band, so without it the walk can skip, inside the
 * grid, only clusters of a shell smaller than the band; with it, any cluster whose sphere keeps a cell's
 * clearance away from every such voxel, whatever its size. The results are the same, with fewer points read.
 * O(voxels) to build. vs_voxmap_clearance_size()
 * gives the bytes to provide; vs_voxmap_attach_clearance() fills `memory` and points map->clearance into it.
 * The memory must outlive every use of the map. */
#define VS_CLEARANCE_CELL 4
VS_API size_t vs_voxmap_clearance_size(const vs_voxmap* map);
VS_API vs_status vs_voxmap_attach_clearance(vs_voxmap* map, void* memory, size_t size);

/* Stored value of voxel (i,j,k), mesh units. Contract: i < dims[0], j < dims[1], k < dims[2]. */
VS_API float vs_voxmap_value(const vs_voxmap* map, uint32_t i, uint32_t j, uint32_t k);

/* Class of voxel (i,j,k). Same contract as vs_voxmap_value. */
VS_API vs_voxel_class vs_voxmap_class(const vs_voxmap* map, uint32_t i, uint32_t j, uint32_t k);

/* Value of the voxel that contains p (mesh units); value_min outside the grid or for a non-finite p. */
VS_API float vs_voxmap_sample_nearest(const vs_voxmap* map, const double p[3]);

/* Trilinear interpolation between voxel centers (clamped to the outermost centers); value_min outside the
 * grid or for a non-finite p. */
VS_API float vs_voxmap_sample_trilinear(const vs_voxmap* map, const double p[3]);

/* XXH64 (Collet), as used for the file's checksums. */
VS_API uint64_t vs_xxh64(const void* data, size_t size, uint64_t seed);

#ifdef __cplusplus
}
#endif

#endif /* VOXSHELL_VOXMAP_H */

// The voxmap's bricks (vs_voxmap_attach_bricks), its clearance's cells and its far exterior as stored: the
// one description that the code building them, the contact walk and the SIMD kernel share.
#pragma once
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>

#include "voxshell/voxmap.h"

namespace voxshell::detail {

// A brick is one 64-byte cache line: 4 x 2 x 2 floats (f32 bricks) or 4 x 4 x 2 int16 (i16 bricks: an i16
// voxmap's codes, or an f32 voxmap's values rounded to codes), x fastest. 4 x 4 x 4 bricks, x fastest, make
// a tile of 4 KiB, one page: a surface then touches few pages, not one per brick row it crosses (with rows of
// bricks, 10k points of a shell touched as many pages, more than a core's TLB holds; each read then walked
// the page tables). Tiles run x fastest, then y, then z. `bricks` is the bricks' vs_encoding.
inline int brick_row_bits(uint32_t bricks) {  // log2 of a brick's rows along y
  return bricks == VS_ENCODING_I16 ? 2 : 1;
}

// Tiles along x, y, z (16 x 8 x 8 voxels of f32 bricks, 16 x 16 x 8 of i16 ones).
inline void brick_counts(const vs_voxmap& m, uint32_t bricks, uint64_t n[3]) {
  const uint32_t ty = 4u << brick_row_bits(bricks);
  n[0] = (uint64_t(m.dims[0]) + 15) / 16;
  n[1] = (uint64_t(m.dims[1]) + ty - 1) / ty;
  n[2] = (uint64_t(m.dims[2]) + 7) / 8;
}

// Where voxel (i, j, k) sits in the tiles (n from brick_counts), in values (floats or int16) from the first:
// the tile, then in it the brick (x, y, z two bits each), then the voxel in the brick.
inline uint64_t brick_slot(const uint64_t n[3], int row_bits, uint32_t i, uint32_t j, uint32_t k) {
  const uint64_t t = (uint64_t(k >> 3) * n[1] + (j >> (row_bits + 2))) * n[0] + (i >> 4);
  const uint32_t rows = (1u << row_bits) - 1;
  const uint32_t brick = ((i >> 2) & 3) | (((j >> row_bits) & 3) << 2) | (((k >> 1) & 3) << 4);
  const uint32_t voxel = (i & 3) | ((j & rows) << 2) | ((k & 1) << (2 + row_bits));
  return (t << (9 + row_bits)) | (uint64_t(brick) << (3 + row_bits)) | voxel;
}

// Whether the SIMD kernel can index bricks of that encoding: all their values with 32-bit integers, and,
// along y and z where the grid is longer than 16 voxels, both y >> 4 (z >> 4) and the stride from one 16
// voxels to the next, in tiles, in 15 bits (the nearest mode multiplies them as pairs of int16).
inline bool bricks_indexable(const vs_voxmap& m, uint32_t bricks) {
  uint64_t n[3];
  brick_counts(m, bricks, n);
  const int rb = brick_row_bits(bricks);
  if ((n[0] * n[1] * n[2]) << (9 + rb) >= (uint64_t(1) << 31)) return false;
  const uint64_t stride[3] = {0, brick_slot(n, rb, 0, 16, 0) >> (9 + rb),
                              brick_slot(n, rb, 0, 0, 16) >> (9 + rb)};
  for (int a = 1; a < 3; ++a)
    if (m.dims[a] > 16 && (stride[a] > 32767 || m.dims[a] > 16u * 32768)) return false;
  return true;
}

// Codes of `scale` (an i16 voxmap's value_scale, or its bricks'): the far exterior is value_min's nearest
// code (the writer's rounding), which reads back a little above value_min itself.
inline int16_t far_code(const vs_voxmap& m, double scale) {
  const double code = scale > 0 ? std::nearbyint(m.value_min / scale) : 0;
  return int16_t(code < -32767 ? -32767 : (code > 32767 ? 32767 : code));
}
inline int16_t far_code(const vs_voxmap& m) {
  return far_code(m, m.value_scale);
}

// The clearance's cells (vs_voxmap_attach_clearance) along x, y, z, and the cell that holds voxel (i, j, k).
inline void clearance_counts(const vs_voxmap& m, uint64_t n[3]) {
  for (int a = 0; a < 3; ++a) n[a] = (uint64_t(m.dims[a]) + VS_CLEARANCE_CELL - 1) / VS_CLEARANCE_CELL;
}
inline uint64_t clearance_cell(const uint64_t n[3], uint32_t i, uint32_t j, uint32_t k) {
  constexpr uint32_t C = VS_CLEARANCE_CELL;
  return (uint64_t(k / C) * n[1] + j / C) * n[0] + i / C;
}

// The far exterior as the kernels read it (float): values at or below it contribute nothing.
inline float far_as_read(const vs_voxmap& m) {
  double far = m.value_min;
  if (m.encoding == VS_ENCODING_I16) {
    const double code = far_code(m);  // read back by the scalar and the SIMD kernel
    far = std::max(double(float(code * m.value_scale)), double(float(code) * float(m.value_scale)));
  }
  return float(std::max(far, -double(FLT_MAX)));
}

}  // namespace voxshell::detail

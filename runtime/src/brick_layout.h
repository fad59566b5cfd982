// The voxmap's bricks (vs_voxmap_attach_bricks) and its far exterior as stored: the one description the
// reader that builds the bricks, the contact frame and the SIMD kernel share.
#pragma once
#include <cmath>
#include <cstdint>

#include "voxshell/voxmap.h"

namespace voxshell::detail {

// A brick is one 64-byte cache line: 4 x 2 x 2 floats (f32 voxmaps) or 4 x 4 x 2 int16 (i16), x fastest.
inline int brick_row_bits(const vs_voxmap& m) {  // log2 of a brick's rows along y
  return m.encoding == VS_ENCODING_I16 ? 2 : 1;
}

// Bricks along x, y, z.
inline void brick_counts(const vs_voxmap& m, uint64_t n[3]) {
  const uint64_t rows = uint64_t(1) << brick_row_bits(m);
  n[0] = (uint64_t(m.dims[0]) + 3) / 4;
  n[1] = (uint64_t(m.dims[1]) + rows - 1) / rows;
  n[2] = (uint64_t(m.dims[2]) + 1) / 2;
}

// Where voxel (i, j, k) sits in the bricks, in values (floats or int16) from the first brick.
inline uint64_t brick_slot(const uint64_t n[3], int row_bits, uint32_t i, uint32_t j, uint32_t k) {
  const uint64_t b = (uint64_t(k >> 1) * n[1] + (j >> row_bits)) * n[0] + (i >> 2);
  const uint32_t rows = 1u << row_bits;
  return (b << (3 + row_bits)) | (i & 3) | ((j & (rows - 1)) << 2) | ((k & 1) << (2 + row_bits));
}

// An i16 voxmap stores its far exterior as value_min's nearest code (the writer's rounding), which reads back
// a little above value_min itself.
inline int16_t far_code(const vs_voxmap& m) {
  const double code = m.value_scale > 0 ? std::nearbyint(m.value_min / m.value_scale) : 0;
  return int16_t(code < -32767 ? -32767 : (code > 32767 ? 32767 : code));
}

}  // namespace voxshell::detail

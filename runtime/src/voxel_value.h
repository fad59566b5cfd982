// The stored value of one voxel, read in place: the one reader the voxmap API, the contact walk and the
// scalar kernel share.
#pragma once
#include <cstdint>
#include <cstring>

#include "byte_order.h"
#include "voxshell/voxmap.h"

namespace voxshell::detail {

// Voxel `index` (x fastest), mesh units. Little-endian in the file whatever the host.
inline float stored_value(const vs_voxmap& m, uint64_t index) {
  if (m.encoding == VS_ENCODING_F32) {
    const uint32_t bits = rd_u32(m.values + 4 * index);
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }
  const unsigned char* p = m.values + 2 * index;
  const int16_t q = int16_t(uint16_t(p[0]) | uint16_t(p[1]) << 8);
  return float(double(q) * m.value_scale);
}

}  // namespace voxshell::detail

// Little-endian field reads and the header checksum shared by the runtime's file readers.
#pragma once
#include <cstdint>
#include <cstring>

#include "voxshell/voxmap.h"

namespace voxshell::detail {

inline uint32_t rd_u32(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
inline uint64_t rd_u64(const unsigned char* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline double rd_f64(const unsigned char* p) {
  const uint64_t bits = rd_u64(p);
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

// XXH64 of [0, hash_offset) seeded with XXH64 of what follows the 8-byte hash field up to header_size, so a
// reader needs no scratch copy of the header.
inline uint64_t header_hash(const unsigned char* b, uint32_t header_size, uint32_t hash_offset) {
  const uint32_t after = hash_offset + 8;
  const uint64_t tail = vs_xxh64(b + after, header_size - after, 0);
  return vs_xxh64(b, hash_offset, tail);
}

}  // namespace voxshell::detail

// Little-endian field writes into a byte string, shared by the file writers.
#pragma once
#include <cstdint>
#include <cstring>
#include <string>

namespace voxshell {

inline void put_u32(std::string& s, size_t off, uint32_t v) {
  for (int i = 0; i < 4; ++i) s[off + i] = char((v >> (8 * i)) & 0xFF);
}
inline void put_u64(std::string& s, size_t off, uint64_t v) {
  for (int i = 0; i < 8; ++i) s[off + i] = char((v >> (8 * i)) & 0xFF);
}
inline void put_f64(std::string& s, size_t off, double d) {
  uint64_t u;
  std::memcpy(&u, &d, 8);
  put_u64(s, off, u);
}
inline void put_f32(std::string& s, size_t off, float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  put_u32(s, off, u);
}

}  // namespace voxshell

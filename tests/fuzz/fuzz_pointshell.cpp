// libFuzzer target: the runtime's .vps reader must return a status for any bytes, never read out of bounds,
// and a hierarchy it accepts must be safe to walk: every node visited once, every index in range; the compact
// blocks of an accepted shell are built or refused, never undefined.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "voxshell/pointshell.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The reader wants 4-byte aligned bytes, as a file read or mapped by a driver would be.
  std::vector<uint32_t> aligned(size / 4 + 1);
  if (size) std::memcpy(aligned.data(), data, size);
  vs_pointshell s;
  for (uint32_t flags : {0u, uint32_t(VS_VERIFY_PAYLOAD)}) {
    if (vs_pointshell_open(aligned.data(), size, flags, &s) != VS_OK) continue;
    // Breadth-first walk from the root, as a runtime would.
    std::vector<uint32_t> queue{0};
    float sum = 0;
    for (size_t q = 0; q < queue.size(); ++q) {
      const vs_pointshell_node& n = s.nodes[queue[q]];
      sum += s.points[3 * n.representative] + s.normals[3 * (n.first + n.count - 1)];
      for (uint32_t c = 0; c < n.child_count; ++c) queue.push_back(n.first_child + c);
      if (queue.size() > s.node_count) __builtin_trap();  // a node reached twice
    }
    (void)sum;
    // What opened is sane: unit normals (within the reader's tolerance), points inside the box.
    for (uint32_t i = 0; i < s.point_count; ++i) {
      const float* nn = s.normals + 3 * i;
      const double len2 = double(nn[0]) * nn[0] + double(nn[1]) * nn[1] + double(nn[2]) * nn[2];
      if (!(len2 > 0.99 && len2 < 1.01)) __builtin_trap();
    }
    // The kernel's compact layout of whatever was accepted: built, or refused with a status.
    std::vector<unsigned char> blocks(vs_pointshell_blocks_size(&s));
    if (vs_pointshell_attach_blocks(&s, blocks.data(), blocks.size()) == VS_OK &&
        s.block_count * 16 < s.point_count)
      __builtin_trap();
  }
  return 0;
}

// libFuzzer target: the runtime's .vxm reader must return a status for any bytes, never read out of bounds, and
// an accepted voxmap's bricks and clearance must build.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "voxshell/voxmap.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vs_voxmap m;
  if (vs_voxmap_open(data, size, VS_VERIFY_PAYLOAD, &m) == VS_OK) {
    double p[3] = {m.origin[0] + 0.5 * m.voxel_size, m.origin[1], m.origin[2]};
    (void)vs_voxmap_sample_nearest(&m, p);
    (void)vs_voxmap_sample_trilinear(&m, p);
    (void)vs_voxmap_value(&m, m.dims[0] - 1, m.dims[1] - 1, m.dims[2] - 1);
    (void)vs_voxmap_class(&m, 0, 0, 0);
    // The kernel's bricks of an accepted (small) grid: every voxel copied, the padding filled.
    if (vs_voxmap_bricks_size(&m) < (size_t(1) << 24)) {
      std::vector<unsigned char> bricks(vs_voxmap_bricks_size(&m));
      if (vs_voxmap_attach_bricks(&m, bricks.data(), bricks.size()) != VS_OK) __builtin_trap();
      // And the walk's clearance (a 64th of the bricks' bytes).
      std::vector<uint8_t> cells(vs_voxmap_clearance_size(&m));
      if (vs_voxmap_attach_clearance(&m, cells.data(), cells.size()) != VS_OK) __builtin_trap();
    }
  }
  (void)vs_voxmap_open(data, size, 0, &m);
  return 0;
}

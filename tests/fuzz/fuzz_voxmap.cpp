// libFuzzer target: the runtime's .vxm reader must return a status for any bytes, never read out of bounds,
// and an accepted voxmap's bricks and clearance must build.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "voxshell/voxmap.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vs_voxmap m;
  if (vs_voxmap_open(data, size, VS_VERIFY_PAYLOAD, &m) == VS_OK) {
    double p[3] = {m.origin[0] + 0.5 * m.voxel_size, m.origin[1], m.origin[2]};
    // What opened is sane (issue 20: a checksum proves integrity, not sanity): finite values in range.
    const float a = vs_voxmap_sample_nearest(&m, p), b = vs_voxmap_sample_trilinear(&m, p);
    // (Within the reader's tolerance: an int16 code may lie one code outside, floats round once.)
    const double slack = (m.encoding == VS_ENCODING_I16 ? m.value_scale : 0) +
                         1e-6 * (std::fabs(m.value_min) + std::fabs(m.value_max));
    for (float v : {a, b})
      if (!(v >= m.value_min - slack && v <= m.value_max + slack)) __builtin_trap();
    (void)vs_voxmap_value(&m, m.dims[0] - 1, m.dims[1] - 1, m.dims[2] - 1);
    (void)vs_voxmap_class(&m, 0, 0, 0);
    // The kernel's bricks of an accepted (small) grid: every voxel copied, the padding filled (0 bytes: a
    // grid the kernel cannot index in bricks).
    const size_t bricks_size = vs_voxmap_bricks_size(&m);
    if (bricks_size > 0 && bricks_size < (size_t(1) << 24)) {
      std::vector<unsigned char> bricks(bricks_size);
      if (vs_voxmap_attach_bricks(&m, bricks.data(), bricks.size()) != VS_OK) __builtin_trap();
      // An f32 voxmap's values rounded to int16 bricks: refused only for a header no code can hold.
      if (m.encoding == VS_ENCODING_F32) {
        vs_voxmap r = m;
        std::vector<unsigned char> rounded(vs_voxmap_bricks_size_as(&r, VS_ENCODING_I16));
        const vs_status st = vs_voxmap_attach_bricks_as(&r, VS_ENCODING_I16, rounded.data(), rounded.size());
        if (st != VS_OK && st != VS_ERR_INVALID_ARGUMENT) __builtin_trap();
        if (st == VS_OK && !(r.bricks_error >= 0)) __builtin_trap();  // never NaN
      }
      // And the walk's clearance (a 64th of the bricks' bytes).
      std::vector<uint8_t> cells(vs_voxmap_clearance_size(&m));
      if (vs_voxmap_attach_clearance(&m, cells.data(), cells.size()) != VS_OK) __builtin_trap();
    }
  }
  (void)vs_voxmap_open(data, size, 0, &m);
  return 0;
}

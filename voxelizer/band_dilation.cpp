// Chebyshev dilation of a voxel mask by separable passes: the maximum over a cube of (2r + 1)^3 voxels is the
// maximum along x of the maxima along y of the maxima along z, so three 1D passes do it. The exact pass's
// exterior band: every voxel within the band of a surface voxel.
#include "voxelizer/band_dilation.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>

#include "runtime/src/simd_dispatch.h"
#include "voxelizer/voxel_state.h"

namespace voxshell {
namespace {

// Byte loops over the grid take restrict pointers and a count by value: uint8_t stores may alias anything,
// and would otherwise force the compiler to reload bounds and give up on vectorising.
VOXSHELL_WIDE_CLONES
void mark_equal(const uint8_t* __restrict in, uint8_t* __restrict out, size_t n, uint8_t value) {
  for (size_t i = 0; i < n; ++i) out[i] = in[i] == value;
}

VOXSHELL_WIDE_CLONES
void or_into(uint8_t* __restrict out, const uint8_t* __restrict in, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] |= in[i];
}

}  // namespace

void dilate_chebyshev(const GridSpec& g, GridVector<uint8_t>& mask, int r) {
  if (r <= 0) return;
  const ptrdiff_t nx = g.nx, ny = g.ny, nz = g.nz, plane = nx * ny;
  GridVector<uint8_t> tmp(mask.size());
  // out[q] = OR of in[q + d * step] over |d| <= r and 0 <= q/step + d < len, for `count` lines of `len`
  // elements.
  auto pass = [&](const uint8_t* in, uint8_t* out, ptrdiff_t lines, ptrdiff_t line_stride, ptrdiff_t len,
                  ptrdiff_t step, ptrdiff_t width) {
    tbb::parallel_for(
        tbb::blocked_range<ptrdiff_t>(0, lines, 1), [&](const tbb::blocked_range<ptrdiff_t>& br) {
          for (ptrdiff_t line = br.begin(); line != br.end(); ++line) {
            const uint8_t* src = in + line * line_stride;
            uint8_t* dst = out + line * line_stride;
            for (ptrdiff_t q = 0; q < len; ++q) {
              uint8_t* o = dst + q * step;
              std::memcpy(o, src + q * step, size_t(width));
              const ptrdiff_t lo = std::max<ptrdiff_t>(0, q - r), hi = std::min<ptrdiff_t>(len - 1, q + r);
              for (ptrdiff_t d = lo; d <= hi; ++d) or_into(o, src + d * step, size_t(width));
            }
          }
        });
  };
  // x: elements are bytes, one line per row.
  tbb::parallel_for(tbb::blocked_range<ptrdiff_t>(0, ny * nz, 64),
                    [&](const tbb::blocked_range<ptrdiff_t>& br) {
                      for (ptrdiff_t row = br.begin(); row != br.end(); ++row) {
                        const uint8_t* src = mask.data() + row * nx;
                        uint8_t* dst = tmp.data() + row * nx;
                        std::memcpy(dst, src, size_t(nx));
                        for (ptrdiff_t d = 1; d <= r; ++d) {
                          or_into(dst, src + d, size_t(nx - d));
                          or_into(dst + d, src, size_t(nx - d));
                        }
                      }
                    });
  pass(tmp.data(), mask.data(), nz, plane, ny, nx, nx);  // y: rows within each plane
  // z: planes, split into strips so that both cores share the work.
  const ptrdiff_t strip = 8192, strips = (plane + strip - 1) / strip;
  tbb::parallel_for(tbb::blocked_range<ptrdiff_t>(0, strips, 1),
                    [&](const tbb::blocked_range<ptrdiff_t>& br) {
                      for (ptrdiff_t s = br.begin(); s != br.end(); ++s) {
                        const ptrdiff_t lo = s * strip, w = std::min(strip, plane - lo);
                        for (ptrdiff_t k = 0; k < nz; ++k) {
                          uint8_t* o = tmp.data() + k * plane + lo;
                          std::memcpy(o, mask.data() + k * plane + lo, size_t(w));
                          for (ptrdiff_t d = std::max<ptrdiff_t>(0, k - r); d <= std::min(nz - 1, k + r); ++d)
                            or_into(o, mask.data() + d * plane + lo, size_t(w));
                        }
                      }
                    });
  mask.swap(tmp);
}

GridVector<uint8_t> surface_band(const GridSpec& g, const VoxelStates& state, int r) {
  GridVector<uint8_t> band(state.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, state.size(), 1 << 16),
                    [&](const tbb::blocked_range<size_t>& br) {
                      mark_equal(state.data() + br.begin(), band.data() + br.begin(), br.size(), kSurface);
                    });
  dilate_chebyshev(g, band, r);
  return band;
}

}  // namespace voxshell

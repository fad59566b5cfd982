// The contact walk's coarse map of a voxmap's far exterior (voxshell/voxmap.h, vs_voxmap_attach_clearance):
// cells of VS_CLEARANCE_CELL^3 voxels, each with its chessboard distance, in cells, to the nearest cell that
// holds a voxel above the far exterior. Two raster passes over the 3x3x3 neighbourhood (Rosenfeld & Pfaltz,
// "Sequential operations in digital picture processing", J. ACM 13(4), 1966), exact for that metric.
#include <algorithm>
#include <cstring>

#include "brick_layout.h"
#include "voxel_value.h"
#include "voxshell/voxmap.h"

namespace {

// One pass: every cell takes the smallest of itself and each neighbour before it in the pass's order plus
// one (sign +1: the raster order, neighbours at lower indices; -1: the reverse).
void pass(uint8_t* d, const uint64_t n[3], int sign) {
  const int64_t nx = int64_t(n[0]), ny = int64_t(n[1]), nz = int64_t(n[2]);
  for (int64_t s = 0; s < nx * ny * nz; ++s) {
    const int64_t c = sign > 0 ? s : nx * ny * nz - 1 - s;
    const int64_t x = c % nx, y = c / nx % ny, z = c / (nx * ny);
    int v = d[c];
    for (int dz = -1; dz <= 0; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          // The 13 neighbours that precede the cell in raster order (dz, dy, dx lexicographically negative).
          if (dz == 0 && (dy > 0 || (dy == 0 && dx >= 0))) continue;
          const int64_t X = x + sign * dx, Y = y + sign * dy, Z = z + sign * dz;
          if (X < 0 || Y < 0 || Z < 0 || X >= nx || Y >= ny || Z >= nz) continue;
          v = std::min(v, d[(Z * ny + Y) * nx + X] + 1);
        }
    d[c] = uint8_t(std::min(v, 255));
  }
}

}  // namespace

extern "C" size_t vs_voxmap_clearance_size(const vs_voxmap* map) {
  if (!map) return 0;
  uint64_t n[3];
  voxshell::detail::clearance_counts(*map, n);
  return size_t(n[0] * n[1] * n[2]);
}

extern "C" vs_status vs_voxmap_attach_clearance(vs_voxmap* map, void* memory, size_t size) {
  if (!map || !memory || !map->values || size < vs_voxmap_clearance_size(map)) return VS_ERR_INVALID_ARGUMENT;
  uint64_t n[3];
  voxshell::detail::clearance_counts(*map, n);
  auto* d = static_cast<uint8_t*>(memory);
  std::memset(d, 255, size_t(n[0] * n[1] * n[2]));
  // Cells with a voxel the kernels would not skip (NaN, as they read it, is skipped too).
  const float far = voxshell::detail::far_as_read(*map);
  const uint32_t nx = map->dims[0], ny = map->dims[1], nz = map->dims[2];
  for (uint32_t k = 0; k < nz; ++k)
    for (uint32_t j = 0; j < ny; ++j)
      for (uint32_t i = 0; i < nx; ++i)
        if (voxshell::detail::stored_value(*map, i + uint64_t(nx) * (j + uint64_t(ny) * k)) > far)
          d[voxshell::detail::clearance_cell(n, i, j, k)] = 0;
  pass(d, n, 1);
  pass(d, n, -1);
  map->clearance = d;
  return VS_OK;
}

// The voxel grid: dimensions, origin (minimum corner of voxel (0,0,0)) and voxel size. Offline stages work in
// grid-local coordinates, local = (world - origin) / voxel_size, in which voxel (i,j,k) spans
// [i,i+1]x[j,j+1]x[k,k+1] and has its center at (i+0.5, j+0.5, k+0.5): coordinates stay small and exact far
// from the world origin.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/status.h"
#include "core/vec3.h"

namespace voxshell {

struct GridSpec {
  uint32_t nx = 0, ny = 0, nz = 0;
  Vec3 origin;
  double voxel_size = 0;

  size_t count() const { return size_t(nx) * ny * nz; }
  size_t index(uint32_t i, uint32_t j, uint32_t k) const { return i + size_t(nx) * (j + size_t(ny) * k); }
  Vec3 to_local(Vec3 world) const { return (world - origin) / voxel_size; }
  // Grid-local minimum corner of the voxel with linear index v; its center is this + 0.5.
  Vec3 corner_local(size_t v) const {
    return {double(v % nx), double((v / nx) % ny), double(v / (size_t(nx) * ny))};
  }
};

// Voxels [lo, hi) of one row (along x); rows are numbered j + k * ny. lo >= hi: none.
struct RowSpan {
  int lo, hi;
  bool contains(int i) const { return lo <= i && i < hi; }
};

// Grid around [lo, hi] with voxel_size, or with `resolution` voxels along the longest side when voxel_size is
// 0, padded by at least `margin` exterior voxels on every side (the bounding box is centered in the padded
// grid).
StatusOr<GridSpec> make_grid(Vec3 lo, Vec3 hi, double voxel_size, int resolution, int margin);

}  // namespace voxshell

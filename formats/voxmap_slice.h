// One slice of a voxmap as a colour-mapped image with a colour bar, for looking at: inside (positive) runs
// dark red to yellow with depth, outside (negative) dark to light blue with distance, surface voxels are
// green, and the clamped far exterior is grey. `voxshell slice` writes it as PNG.
#pragma once
#include <cstdint>
#include <string>

#include "formats/png_image.h"
#include "formats/voxmap_file.h"

namespace voxshell {

struct VoxmapSlice {
  RgbImage image{0, 0};
  uint32_t index = 0;  // the slice drawn, of dims[axis]
};

// axis 0, 1 or 2 (x, y, z); at in [0, 1] of the grid's extent along it.
VoxmapSlice render_slice(const VoxmapData& m, int axis, double at);

}  // namespace voxshell

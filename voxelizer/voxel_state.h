// Per-voxel working state shared by the offline stages.
#pragma once
#include <cstdint>

#include "formats/grid_vector.h"

namespace voxshell {

enum VoxelState : uint8_t {
  kOpen = 0,      // not reached by the exterior flood fill (interior once the fill is done)
  kSurface = 1,   // touched by a triangle
  kExterior = 2,  // reached from the grid border
};

// One VoxelState per voxel, x fastest.
using VoxelStates = GridVector<uint8_t>;

}  // namespace voxshell

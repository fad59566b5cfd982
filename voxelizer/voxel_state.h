// Per-voxel working state shared by the offline stages.
#pragma once
#include <cstdint>

namespace voxshell {

enum VoxelState : uint8_t {
  kOpen = 0,      // not reached by the exterior flood fill (interior once the fill is done)
  kSurface = 1,   // touched by a triangle
  kExterior = 2,  // reached from the grid border
};

}  // namespace voxshell

// Exterior flood fill from every non-surface voxel on the grid border ("universe"), 6-connected, through
// non-surface voxels (McNeely et al. 1999; lecture "The Voxmap-Pointshell Approach"), as a span fill
// (P. Heckbert, "A Seed Fill Algorithm", Graphics Gems, 1990) extended to three dimensions.
// Every voxel it reaches becomes kExterior; what stays kOpen is interior.
#pragma once
#include <cstdint>
#include <vector>

#include "voxelizer/grid.h"
#include "voxelizer/voxel_state.h"

namespace voxshell {

// Returns the number of exterior voxels. With solid, also each row's (j + k * ny) voxels that are not
// exterior, rounded out to one span: from its first to its last surface voxel (lo >= hi: none), which the
// fill finds anyway and which spares the later stages a pass over the grid.
uint64_t flood_fill_exterior(const GridSpec& grid, VoxelStates& state, std::vector<RowSpan>* solid = nullptr);

}  // namespace voxshell

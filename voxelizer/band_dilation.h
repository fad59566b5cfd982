// The exact pass's exterior band as a mask: every voxel within Chebyshev distance r of a surface voxel
// (band_dilation.cpp: separable dilation, whole rows at a time).
#pragma once
#include <cstdint>

#include "core/grid_vector.h"
#include "voxelizer/grid.h"
#include "voxelizer/voxel_state.h"

namespace voxshell {

// mask (one byte a voxel, 0 or 1) becomes 1 wherever a voxel within Chebyshev distance r was 1: three 1D
// dilations, each an OR of 2r + 1 shifted copies of whole rows (x: bytes of a row; y: rows of a plane; z:
// planes), so that every access is sequential and the inner loops vectorise. r is a band width in voxels, a
// few; r <= 0 leaves the mask as it is.
void dilate_chebyshev(const GridSpec& g, GridVector<uint8_t>& mask, int r);

// 1 for every voxel within Chebyshev distance r of a surface voxel (kSurface in state), else 0.
GridVector<uint8_t> surface_band(const GridSpec& g, const VoxelStates& state, int r);

}  // namespace voxshell

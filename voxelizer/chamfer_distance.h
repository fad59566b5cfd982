// Two-pass 3D chamfer distance propagation (G. Borgefors, "On Digital Distance Transforms in Three
// Dimensions", CVGIP: Image Understanding 64(3), 1996). A forward raster pass takes each voxel's minimum over
// its causal neighbours plus the mask weight, and a backward pass the mirror image.
//  - kChamfer345: the 3x3x3 mask <3,4,5>/3; relative error against Euclidean distance -5.7 % .. +10.6 %.
//  - kChamfer5x5x5: the 5x5x5 mask with weights 1, sqrt2, sqrt3, sqrt5, sqrt6 and 3 (the Euclidean lengths of
//    its offsets); relative error 0 .. +4.9 %.
// Seeds carry exact distances (surface voxels seeded with their exact distance to the triangles), so the
// result at a voxel is the seed's exact value plus a chamfer path length.
#pragma once
#include <vector>

#include "voxelizer/grid.h"

namespace voxshell {

enum class ChamferMask { kChamfer345, kChamfer5x5x5 };

// dist: finite at seeds, +inf elsewhere, voxel units; updated in place. With spans (one per row), only the
// voxels inside them are relaxed and the others keep their values: the caller names the region it needs (the
// solid and its exterior band), and paths through voxels outside it are not followed.
void chamfer_propagate(const GridSpec& grid, float* dist, ChamferMask mask,
                       const std::vector<RowSpan>* spans = nullptr);

}  // namespace voxshell

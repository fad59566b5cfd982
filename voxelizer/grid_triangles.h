// A mesh's triangles in grid-local coordinates (grid.h), the form every offline stage computes on.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/vec3.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/grid.h"

namespace voxshell {

// Triangle t of faces, its corners mapped into g's local coordinates, source = t, degenerate flagged. local
// (if given) receives the mapped vertices.
std::vector<Triangle> grid_triangles(const GridSpec& g, const std::vector<Vec3>& vertices,
                                     const std::vector<std::array<uint32_t, 3>>& faces,
                                     std::vector<Vec3>* local = nullptr);

}  // namespace voxshell

// The boundary of the union of overlapping closed parts (CAD assemblies: gears in a housing, bolts in a plate).
//
// Method: a point of a part's surface is buried when a probe just outside its own part (moved 1e-3 voxel along
// the face normal) has generalized winding number >= 1/2, i.e. lies inside another part (fast_winding_number.h).
// A triangle can be partly buried only where another part's surface crosses it, and then both touch one voxel:
// so a triangle none of whose voxels holds another part's triangles is classified whole, by one probe at its
// centroid, and kept as it is. The others ("contested") are clipped to each voxel they touch (Sutherland-Hodgman
// against the six box planes) and each fragment is classified by a probe at its centroid.
// Kept triangles and fragments (fanned into triangles) are the distance primitives; a surface voxel that holds
// buried pieces and no kept one is buried and counts as interior (a voxel faces only touch along its edges stays
// surface).
//
// Exactness: the classification is exact for every fragment that no other part's surface crosses. A fragment
// that another surface crosses inside its voxel is kept or dropped whole, so the distance to the union boundary
// can be off by at most the fragment's diameter, sqrt(3) voxels, and only near such crossings.
// Faces shared by two parts that touch from opposite sides are buried; coplanar faces of parts on the same side
// are kept. Parts must be consistently oriented (outward normals).
#pragma once
#include <cstdint>
#include <vector>

#include "formats/status.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/fast_winding_number.h"
#include "voxelizer/grid.h"
#include "voxelizer/progress.h"
#include "voxelizer/scan_convert.h"

namespace voxshell {

struct UnionBoundary {
  std::vector<Triangle> primitives;      // kept fragments, grid-local coordinates
  std::vector<uint64_t> buried_voxels;  // surface voxels with buried fragments only, sorted
  uint64_t fragments = 0, buried_fragments = 0, contested_triangles = 0;
};

// tris and fwn in grid-local coordinates; hits from scan_convert (reordered here); component: per triangle.
StatusOr<UnionBoundary> union_boundary(const GridSpec& grid, const std::vector<Triangle>& tris,
                                       std::vector<SurfaceHit>& hits, const std::vector<uint32_t>& component,
                                       const FastWindingNumber& fwn, Progress& progress);

// Connected component (through shared vertices) of every triangle, numbered from 0.
std::vector<uint32_t> triangle_components(size_t vertex_count, const std::vector<std::array<uint32_t, 3>>& triangles);

// True if the mesh has two or more connected components whose bounding boxes overlap: then the flood fill alone
// would measure depth to buried faces, and union_boundary is needed.
bool has_overlapping_components(const std::vector<Vec3>& vertices,
                                const std::vector<std::array<uint32_t, 3>>& triangles);

}  // namespace voxshell

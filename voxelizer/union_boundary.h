// The boundary of the union of overlapping closed parts (CAD assemblies: gears in a housing, bolts in a plate).
//
// Method: a point of a part's surface is buried when a probe just outside its own part (moved 1e-3 voxel along
// the face normal) lies inside another part: the generalized winding number of some other part whose bounding
// box holds the probe is >= 1/2 (fast_winding_number.h, one tree a part, so that the probe's own part, whose
// surface it nearly touches and which is the costliest to sum, is never evaluated). A part that overlaps itself
// is not split into its own union.
// A triangle can be partly buried only where another part's surface crosses it, and then both touch one voxel:
// so a triangle none of whose voxels holds another part's triangles is classified whole, by one probe at its
// centroid, and kept as it is. The others ("contested") are clipped to each voxel they touch (Sutherland-Hodgman
// against the six box planes) and each fragment is classified by a probe at its centroid.
// Kept triangles and fragments (fanned into triangles) are the distance primitives; a surface voxel that holds
// buried pieces and no kept one is buried and counts as interior (a voxel faces only touch along its edges stays
// surface).
//
// Exactness: the classification is exact for every fragment that no other part's surface crosses. A fragment
// that another surface crosses inside its voxel is kept or dropped whole. Where one side of the crossing keeps
// its fragment, the distance to the union boundary is off by at most the fragment's diameter, sqrt(3) voxels;
// where both sides drop theirs, the boundary has a gap there and depth is measured to farther fragments:
// `voxshell bench accuracy` (a reference exact wherever the nearest face point is on the union's boundary)
// measures errors up to 2.2 voxels on cycloidal at resolution 32 and 4.7 at 64. Splitting the crossed fragments
// further (to 1/16) was tried: 4.5 million fragments and 73 s at 32, not usable.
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

// Inside/outside of points against the parts of an assembly, one winding-number tree a part.
class PartWinding {
 public:
  // vertices and triangles in grid-local coordinates; component: per triangle (triangle_components).
  PartWinding(const std::vector<Vec3>& vertices, const std::vector<std::array<uint32_t, 3>>& triangles,
              const std::vector<uint32_t>& component);
  // Inside some part other than `own`.
  bool inside_other(Vec3 q, uint32_t own) const;
  // Inside any part: inside the union.
  bool inside_any(Vec3 q) const { return inside_other(q, UINT32_MAX); }

 private:
  std::vector<FastWindingNumber> parts_;
  std::vector<Vec3> lo_, hi_;
  // Coarse grid of cells listing the parts whose box meets the cell.
  Vec3 origin_;
  double cell_ = 1;
  int dims_[3] = {1, 1, 1};
  std::vector<std::vector<uint32_t>> cells_;
};

// tris in grid-local coordinates; hits from scan_convert (reordered here); component: per mesh triangle.
StatusOr<UnionBoundary> union_boundary(const GridSpec& grid, const std::vector<Triangle>& tris,
                                       std::vector<SurfaceHit>& hits, const std::vector<uint32_t>& component,
                                       const PartWinding& parts, Progress& progress);

// Connected component (through shared vertices) of every triangle, numbered from 0.
std::vector<uint32_t> triangle_components(size_t vertex_count, const std::vector<std::array<uint32_t, 3>>& triangles);

// True if the mesh has two or more connected components whose bounding boxes overlap: then the flood fill alone
// would measure depth to buried faces, and union_boundary is needed.
bool has_overlapping_components(const std::vector<Vec3>& vertices,
                                const std::vector<std::array<uint32_t, 3>>& triangles);

}  // namespace voxshell

// The boundary of the union of overlapping closed parts (CAD assemblies: gears in a housing, bolts in a
// plate).
//
// Method: a point of a part's surface is buried when a probe just outside its own part (kContact = 1e-3 voxel
// along the face normal) lies inside another part: the generalized winding number of some other part whose
// bounding box holds the probe is >= 1/2 (fast_winding_number.h, one tree a part, so that the probe's own
// part, whose surface it nearly touches and which is the costliest to sum, is never evaluated). Parts are the
// components joined through manifold edges, so parts that touch along an edge or at a vertex stay apart; a
// part that overlaps itself is not split into its own union. A triangle can be partly buried only where
// another part's surface crosses it, and then both touch one voxel: so a triangle none of whose voxels holds
// another part's triangles is classified whole, by one probe at its centroid. Each other ("contested")
// triangle is split along the trace of every other part's triangle that shares a voxel with it, taken on the
// plane of the probes (kContact above the face) and brought down onto it; then no other part's surface
// crosses a piece between the probes, and one probe at a piece's centroid classifies the whole piece. Kept
// triangles and pieces (fanned into triangles) are the distance primitives; a surface voxel that holds buried
// pieces and no kept one is buried and counts as interior.
//
// Exactness: with closed parts the kept pieces are the union's boundary, so depth is exact to it, but for
// faces that lie within kContact of another part's inside (parts that touch or nearly touch), which count as
// buried. `voxshell bench accuracy` (a reference exact wherever the nearest face point is on the union's
// boundary) measures 0.0000 voxel on cycloidal (100 closed parts, 23,364 crossing faces) at 32 and 64 and
// 0.011 at 128. Open parts (a CAD triangle soup such as 2CylinderEngine) have no inside: a probe's winding
// number there is a fraction and nothing is bounded; 0.51, 1.37 and 3.07 voxels are measured on
// 2CylinderEngine.glb at 32, 64 and 128 (benchmarks/results/assemblies.md). Faces shared by two parts that
// touch from opposite sides are buried; coplanar faces of parts on the same side are kept. Parts must be
// consistently oriented (outward normals).
#pragma once
#include <cstdint>
#include <vector>

#include "core/progress.h"
#include "core/status.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/fast_winding_number.h"
#include "voxelizer/grid.h"
#include "voxelizer/scan_convert.h"

namespace voxshell {

struct UnionBoundary {
  std::vector<Triangle> primitives;     // kept fragments, grid-local coordinates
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

// Connected component of every triangle through manifold edges (two faces), numbered from 0: the parts of an
// assembly, even where two of them touch along an edge or at a vertex.
std::vector<uint32_t> triangle_components(size_t vertex_count,
                                          const std::vector<std::array<uint32_t, 3>>& triangles);

// True if the mesh has two or more components (through shared vertices) whose bounding boxes overlap: then
// the flood fill alone would measure depth to buried faces, and union_boundary is needed. (Overlapping parts
// that share a vertex or an edge form one such component: --union on treats them.)
bool has_overlapping_components(const std::vector<Vec3>& vertices,
                                const std::vector<std::array<uint32_t, 3>>& triangles);

}  // namespace voxshell

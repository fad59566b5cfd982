#include "voxelizer/union_surface.h"

#include <cstdint>

#include "voxelizer/union_boundary.h"

namespace voxshell {
namespace {

// True if two parts share a vertex (whose pseudonormal would mix them).
bool parts_share_a_vertex(const TriangleMesh& mesh, const std::vector<uint32_t>& component) {
  std::vector<uint32_t> vertex_part(mesh.vertices.size(), UINT32_MAX);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (uint32_t v : mesh.triangles[t]) {
      if (vertex_part[v] == UINT32_MAX) vertex_part[v] = component[t];
      if (vertex_part[v] != component[t]) return true;
    }
  return false;
}

}  // namespace

StatusOr<std::unique_ptr<TriangleBvh>> union_surface(const TriangleMesh& mesh, const VoxelGeometry& geo,
                                                     std::vector<SurfaceHit>& hits, SignTests& signs,
                                                     VoxelStates& state, VoxelizeReport& rep,
                                                     Progress& progress, StageTimer& clock) {
  const std::vector<uint32_t> component = triangle_components(mesh.vertices.size(), mesh.triangles);
  signs.set_parts(std::make_unique<PartWinding>(geo.vertices, mesh.triangles, component));
  ASSIGN_OR_RETURN(UnionBoundary ub,
                   union_boundary(geo.grid, geo.triangles, hits, component, *signs.parts(), progress));
  hits.clear();
  hits.shrink_to_fit();
  for (uint64_t v : ub.buried_voxels) state[v] = kOpen;  // buried: interior of the union
  rep.buried_surface_voxels = ub.buried_voxels.size();
  rep.contested_triangles = ub.contested_triangles;
  rep.union_fragments = ub.fragments;
  clock.lap("union boundary");
  if (ub.primitives.empty())
    return Status{Code::kInvalidInput, "every face of the mesh is buried inside another part"};
  auto bvh = std::make_unique<TriangleBvh>(std::move(ub.primitives));
  clock.lap("bvh");
  // When no face crosses another part, every face is wholly kept or wholly buried, and the kept ones are a
  // surface without self-intersections: if it is closed and no two parts share a vertex, a surface voxel's
  // side is the pseudonormal test at its nearest kept point (Baerentzen and Aanaes 2005), the same answer as
  // the parts' winding numbers at a fraction of the cost.
  if (ub.contested_triangles == 0) {
    rep.union_pseudonormal_signs =
        !parts_share_a_vertex(mesh, component) && signs.build_union_pseudonormals();
    clock.lap("pseudonormals");
  }
  return bvh;
}

}  // namespace voxshell

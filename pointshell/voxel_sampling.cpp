#include "pointshell/voxel_sampling.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/grid.h"
#include "voxelizer/grid_triangles.h"
#include "voxelizer/scan_convert.h"
#include "voxelizer/voxel_state.h"

namespace voxshell {

StatusOr<std::vector<SurfaceSample>> voxel_samples(const TriangleMesh& mesh, double h, Progress& progress) {
  ASSIGN_OR_RETURN(const GridSpec g, make_grid(mesh.bbox_min(), mesh.bbox_max(), h, 0, 1));
  if (g.count() > (uint64_t(1) << 31))
    return Status{Code::kTooLarge,
                  "the spacing asks for a " + std::to_string(g.nx) + "x" + std::to_string(g.ny) + "x" +
                      std::to_string(g.nz) + " voxel grid: use a larger spacing or fewer points",
                  "spacing"};
  std::vector<Triangle> tris = grid_triangles(g, mesh.vertices, mesh.triangles);
  VoxelStates state(g.count(), kOpen);
  RETURN_IF_ERROR(scan_convert(g, tris, state, nullptr, progress));
  std::vector<uint64_t> surface;
  for (size_t v = 0; v < state.size(); ++v)
    if (state[v] == kSurface) surface.push_back(v);
  state = {};
  const TriangleBvh bvh(std::move(tris));
  std::vector<SurfaceSample> out(surface.size());
  progress.stage("closest points", surface.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, surface.size(), 256),
                    [&](const tbb::blocked_range<size_t>& r) {
                      uint32_t hint = TriangleBvh::kNone;
                      for (size_t s = r.begin(); s != r.end(); ++s) {
                        const Vec3 c = g.corner_local(surface[s]) + Vec3{0.5, 0.5, 0.5};
                        const TriangleBvh::Hit hit = bvh.nearest(c, HUGE_VAL, hint);
                        hint = hit.triangle;
                        out[s] = {g.origin + hit.point * g.voxel_size, bvh.triangles()[hit.triangle].source};
                      }
                      progress.advance(r.size());
                    });
  if (progress.cancelled()) return Status{Code::kCancelled, "cancelled while sampling"};
  // One point per distinct position (bit-identical closest points come from the same vertex or edge point).
  std::sort(out.begin(), out.end(), [](const SurfaceSample& a, const SurfaceSample& b) {
    return a.p.x != b.p.x   ? a.p.x < b.p.x
           : a.p.y != b.p.y ? a.p.y < b.p.y
           : a.p.z != b.p.z ? a.p.z < b.p.z
                            : a.triangle < b.triangle;
  });
  out.erase(std::unique(out.begin(), out.end(),
                        [](const SurfaceSample& a, const SurfaceSample& b) {
                          return a.p.x == b.p.x && a.p.y == b.p.y && a.p.z == b.p.z;
                        }),
            out.end());
  return out;
}

}  // namespace voxshell

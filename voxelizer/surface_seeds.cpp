#include "voxelizer/surface_seeds.h"

#include <tbb/parallel_for.h>

#include <cmath>

#include "voxelizer/surface_voxel_distance.h"

namespace voxshell {

Status find_surface_seeds(const GridSpec& g, const VoxelStates& state, const std::vector<RowSpan>* solid,
                          const std::vector<Triangle>& on, const TriangleBvh* tree, const SignTests& signs,
                          Progress& progress, SurfaceSeeds* out) {
  SurfaceSeeds& s = *out;
  surface_seeds(g, state, s.voxels, s.row_start, solid);
  s.triangle.resize(s.size());
  s.inside.resize(s.size());
  s.distance.resize(s.size());
  progress.stage("surface distance", (g.nz + 3) / 4);
  // Each seed's side is taken as soon as its distance is final.
  surface_voxel_distance(
      g, on, tree, s.voxels, s.row_start, progress, [&](size_t i, const TriangleBvh::Hit& hit) {
        s.triangle[i] = hit.triangle;
        s.distance[i] = float(std::sqrt(hit.dist2));
        s.inside[i] = signs.surface_inside(g.corner_local(s.voxels[i]) + Vec3{0.5, 0.5, 0.5}, hit, on);
      });
  if (progress.cancelled()) return Status{Code::kCancelled, "cancelled during the surface distance pass"};
  return Status::Ok();
}

void store_seeds(const SurfaceSeeds& seeds, SignedClamp clamp, float* values) {
  // Seeds are distinct voxels, so their values are written in parallel.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, seeds.size(), 1024),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t s = r.begin(); s != r.end(); ++s)
                        values[seeds.voxels[s]] = clamp(seeds.distance[s], seeds.inside[s]);
                    });
}

}  // namespace voxshell

#include "voxelizer/grid_triangles.h"

#include <tbb/parallel_for.h>

#include "core/point_triangle_distance.h"

namespace voxshell {

std::vector<Triangle> grid_triangles(const GridSpec& g, const std::vector<Vec3>& vertices,
                                     const std::vector<std::array<uint32_t, 3>>& faces,
                                     std::vector<Vec3>* local) {
  std::vector<Vec3> own;
  std::vector<Vec3>& lv = local ? *local : own;
  lv.resize(vertices.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, lv.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) lv[i] = g.to_local(vertices[i]);
  });
  std::vector<Triangle> tris(faces.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, tris.size(), 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t t = r.begin(); t != r.end(); ++t) {
                        const auto& f = faces[t];
                        tris[t] = {lv[f[0]], lv[f[1]], lv[f[2]], uint32_t(t), false};
                        tris[t].degenerate = is_degenerate(tris[t].a, tris[t].b, tris[t].c);
                      }
                    });
  return tris;
}

}  // namespace voxshell

#include "core/triangle_mesh.h"

#include <cmath>

namespace voxshell {

Vec3 TriangleMesh::bbox_min() const {
  Vec3 m{HUGE_VAL, HUGE_VAL, HUGE_VAL};
  for (const auto& v : vertices) m = vmin(m, v);
  return m;
}

Vec3 TriangleMesh::bbox_max() const {
  Vec3 m{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto& v : vertices) m = vmax(m, v);
  return m;
}

}  // namespace voxshell

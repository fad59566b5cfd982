// The indexed triangle mesh every offline stage consumes (the readers in formats/mesh.h make it).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace voxshell {

struct TriangleMesh {
  std::vector<Vec3> vertices;  // mesh units, double
  std::vector<std::array<uint32_t, 3>>
      triangles;                       // counter-clockwise seen from outside, where the file says so
  uint64_t source_hash = 0;            // XXH64 of the source file's bytes (0 when built in memory)
  uint32_t polygons_triangulated = 0;  // faces with more than 3 corners that were fanned

  Vec3 bbox_min() const;
  Vec3 bbox_max() const;
};

}  // namespace voxshell

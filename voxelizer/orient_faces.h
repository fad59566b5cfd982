// Consistent face orientation for the sign tests: which faces to flip so that every manifold edge (one used
// by exactly two faces) is used in opposite directions by its two faces, found breadth-first across manifold
// edges, component by component. A component that needs no flip is left as given. One that does is then
// turned as a whole: outward (positive signed volume) when it is closed, else towards the orientation most of
// its faces already had. Meshes from CAD exports often mix orientations; pseudonormal and winding-number
// signs assume one.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "formats/vec3.h"

namespace voxshell {

struct FaceOrientation {
  std::vector<uint8_t> flipped;  // per triangle: 1 if its orientation is to be reversed
  size_t flips = 0;              // how many are
  size_t non_orientable =
      0;  // components with a manifold edge used the same way by both faces after the search
};

FaceOrientation orient_faces(const std::vector<Vec3>& vertices,
                             const std::vector<std::array<uint32_t, 3>>& triangles);

}  // namespace voxshell

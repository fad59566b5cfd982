// Consistent face orientation for the sign tests: which faces to flip so that every manifold edge (one used
// by exactly two faces) is used in opposite directions by its two faces, found breadth-first across manifold
// edges, component by component. Each component then goes one way round as a whole: a closed one that lies
// inside no other closed one outward (positive signed volume: an inside-out export is turned); any other as
// most of its faces already were (inside another, inward is a cavity and outward a part of an assembly, and
// only the mesh can say which). Meshes from CAD exports often mix orientations; pseudonormal and
// winding-number signs assume one.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/vec3.h"
#include "voxelizer/edge_runs.h"

namespace voxshell {

struct FaceOrientation {
  std::vector<uint8_t> flipped;  // per triangle: 1 if its orientation is to be reversed
  size_t flips = 0;              // how many are
  size_t non_orientable =
      0;  // components with a manifold edge used the same way by both faces after the search
};

// edges: edge_runs(vertices.size(), triangles) if the caller has it (it is computed otherwise).
FaceOrientation orient_faces(const std::vector<Vec3>& vertices,
                             const std::vector<std::array<uint32_t, 3>>& triangles,
                             const EdgeRuns* edges = nullptr);

}  // namespace voxshell

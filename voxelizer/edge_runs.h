// A mesh's edges from its index triples: every half-edge h = 3 t + c (corner c to c + 1 of triangle t) that
// joins two distinct vertices, grouped by its lower vertex (counting sort) and, within that, by its upper
// one, so that the half-edges of one edge are contiguous. Shared by the face orientation and the
// pseudonormals.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace voxshell {

struct EdgeRuns {
  std::vector<uint32_t> half;  // half-edge ids, those of one edge contiguous
  std::vector<uint32_t> run;   // edge e is half[run[e] .. run[e + 1])
  size_t edges() const { return run.size() - 1; }
  // True if every edge has an even number of faces: no boundary, counted mod 2 (a non-manifold edge of four
  // faces counts as closed).
  bool closed_mod2() const {
    for (size_t e = 0; e < edges(); ++e)
      if ((run[e + 1] - run[e]) % 2) return false;
    return true;
  }
};

EdgeRuns edge_runs(size_t vertex_count, const std::vector<std::array<uint32_t, 3>>& triangles);

}  // namespace voxshell

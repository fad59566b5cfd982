#include "core/mesh_check.h"

#include <algorithm>
#include <numeric>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "core/point_triangle_distance.h"

namespace voxshell {

MeshCheck check_mesh(const TriangleMesh& mesh, bool self_intersections) {
  MeshCheck r;
  r.triangles = mesh.triangles.size();
  r.vertices = mesh.vertices.size();
  r.bbox_min = mesh.bbox_min();
  r.bbox_max = mesh.bbox_max();
  struct EdgeUse {
    uint32_t count = 0;
    int forward = 0;  // +1 per face that goes low -> high, -1 per face that goes high -> low
  };
  std::unordered_map<uint64_t, EdgeUse> edges;
  edges.reserve(mesh.triangles.size() * 2);
  std::vector<uint32_t> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::unordered_set<std::string> triples;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    const bool repeated = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    if (repeated || is_degenerate(a, b, c)) ++r.degenerate_triangles;
    std::array<uint32_t, 3> s = t;
    std::sort(s.begin(), s.end());
    if (!triples.insert(std::string(reinterpret_cast<const char*>(s.data()), sizeof s)).second)
      ++r.duplicate_triangles;
    for (int e = 0; e < 3; ++e) {
      const uint32_t u = t[e], v = t[(e + 1) % 3];
      if (u == v) continue;
      EdgeUse& use = edges[u < v ? (uint64_t(u) << 32 | v) : (uint64_t(v) << 32 | u)];
      ++use.count;
      use.forward += u < v ? 1 : -1;
      parent[find(u)] = find(v);
    }
    r.signed_volume += dot(a, cross(b, c)) / 6.0;
  }
  for (const auto& [key, use] : edges) {
    if (use.count == 1) ++r.boundary_edges;
    if (use.count > 2) ++r.non_manifold_edges;
    if (use.count == 2 && use.forward != 0) ++r.inconsistent_edges;
  }
  std::unordered_set<uint32_t> roots;
  for (const auto& t : mesh.triangles) roots.insert(find(t[0]));
  r.components = roots.size();
  r.watertight = r.boundary_edges == 0 && r.non_manifold_edges == 0;
  if (r.watertight) r.volume = std::fabs(r.signed_volume);
  if (self_intersections) {
    std::vector<uint8_t> flagged;
    const SelfIntersections si =
        find_self_intersections(mesh, &flagged, self_intersection_budget(mesh.triangles.size()));
    r.self_intersecting_pairs = si.pairs;
    r.self_intersections_complete = si.complete;
    r.self_intersection_candidates = si.candidates;
    r.self_intersecting_triangles = uint64_t(std::count(flagged.begin(), flagged.end(), 1));
  }
  return r;
}

}  // namespace voxshell

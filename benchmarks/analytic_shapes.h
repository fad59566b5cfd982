// Analytic meshes with known distances, for the tests and the benchmarks' synthetic scenes: a
// box, an icosphere, and the box's exact signed distance.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "core/triangle_mesh.h"

namespace voxshell::shapes {

// Axis-aligned box, outward-oriented, 12 triangles.
inline TriangleMesh make_box(Vec3 lo, Vec3 hi) {
  TriangleMesh m;
  for (int c = 0; c < 8; ++c)
    m.vertices.push_back({c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z});
  const uint32_t f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (auto& t : f) m.triangles.push_back({t[0], t[1], t[2]});
  return m;
}

inline void append(TriangleMesh& a, const TriangleMesh& b) {
  const uint32_t off = uint32_t(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) a.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
}

// Icosphere: icosahedron subdivided `level` times, vertices projected on the sphere; outward-oriented.
inline TriangleMesh make_icosphere(Vec3 center, double radius, int level) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<uint32_t, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : v) p = p / norm(p);
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      Vec3 m = (v[a] + v[b]) * 0.5;
      v.push_back(m / norm(m));
      return mid[key] = uint32_t(v.size() - 1);
    };
    std::vector<std::array<uint32_t, 3>> g;
    for (auto& tri : f) {
      uint32_t a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
  TriangleMesh m;
  for (auto& p : v) m.vertices.push_back(center + p * radius);
  m.triangles = f;
  return m;
}

// Octahedron subdivided `level` times (each triangle into four), vertices projected on the unit sphere:
// 8 * 4^level triangles, outward-oriented (the runtime benchmark's shell).
inline TriangleMesh make_octasphere(int level) {
  TriangleMesh m;
  m.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < level; ++l) {
    std::vector<std::array<uint32_t, 3>> next;
    for (const auto& t : m.triangles) {
      uint32_t mid[3];
      for (int e = 0; e < 3; ++e) {
        const Vec3 p = m.vertices[t[e]] + m.vertices[t[(e + 1) % 3]];
        mid[e] = uint32_t(m.vertices.size());
        m.vertices.push_back(p / norm(p));
      }
      next.push_back({t[0], mid[0], mid[2]});
      next.push_back({mid[0], t[1], mid[1]});
      next.push_back({mid[2], mid[1], t[2]});
      next.push_back({mid[0], mid[1], mid[2]});
    }
    m.triangles = std::move(next);
  }
  return m;
}

// Distance from p to the box [lo, hi]: positive inside (to the nearest face), negative outside.
inline double box_signed_distance(Vec3 p, Vec3 lo, Vec3 hi) {
  double out2 = 0, in = HUGE_VAL;
  bool inside = true;
  for (int a = 0; a < 3; ++a) {
    const double d = std::max({lo[a] - p[a], 0.0, p[a] - hi[a]});
    out2 += d * d;
    if (p[a] <= lo[a] || p[a] >= hi[a]) inside = false;
    in = std::min({in, p[a] - lo[a], hi[a] - p[a]});
  }
  return inside ? in : -std::sqrt(out2);
}

}  // namespace voxshell::shapes

#include "voxelizer/orient_faces.h"

#include <algorithm>

#include "voxelizer/edge_runs.h"

namespace voxshell {

FaceOrientation orient_faces(const std::vector<Vec3>& v, const std::vector<std::array<uint32_t, 3>>& tris,
                             const EdgeRuns* edges) {
  FaceOrientation out;
  const size_t nt = tris.size(), nv = v.size(), nh = 3 * nt;
  out.flipped.assign(nt, 0);
  EdgeRuns own;
  if (!edges) own = edge_runs(nv, tris);
  const EdgeRuns& er = edges ? *edges : own;
  const std::vector<uint32_t>& half = er.half;
  // mate[h]: the other half-edge of a manifold edge (exactly two faces), or none.
  constexpr uint32_t kNone = 0xFFFFFFFFu;
  std::vector<uint32_t> mate(nh, kNone);
  for (size_t e = 0; e < er.edges(); ++e)
    if (er.run[e + 1] - er.run[e] == 2)
      mate[half[er.run[e]]] = half[er.run[e] + 1], mate[half[er.run[e] + 1]] = half[er.run[e]];
  auto ends = [&](uint32_t h) {
    const auto& t = tris[h / 3];
    return std::make_pair(t[h % 3], t[(h % 3 + 1) % 3]);
  };
  // Breadth-first over manifold edges: a neighbour is consistent when it runs the shared edge the other way.
  struct Component {
    std::vector<uint32_t> faces;
    bool closed = true;
    size_t turned = 0;  // faces the search reversed
    double volume = 0;  // signed, six times, with the search's orientation
  };
  std::vector<Component> comps;
  std::vector<int32_t> component(nt, -1);
  std::vector<uint32_t> queue;
  for (uint32_t seed = 0; seed < nt; ++seed) {
    if (component[seed] >= 0) continue;
    const int32_t c = int32_t(comps.size());
    comps.emplace_back();
    Component& comp = comps.back();
    component[seed] = c;
    queue.assign(1, seed);
    bool conflict = false;
    for (size_t q = 0; q < queue.size(); ++q) {
      const uint32_t t = queue[q];
      comp.faces.push_back(t);
      for (uint32_t e = 0; e < 3; ++e) {
        const uint32_t h = 3 * t + e;
        const uint32_t m = mate[h];
        if (m == kNone) continue;
        const uint32_t u = m / 3;
        // Same direction in the input means one of the two must turn.
        const bool same = ends(h).first == ends(m).first;
        const uint8_t want = uint8_t(out.flipped[t] ^ (same ? 1 : 0));
        if (component[u] < 0) {
          component[u] = c;
          out.flipped[u] = want;
          queue.push_back(u);
        } else if (out.flipped[u] != want) {
          conflict = true;
        }
      }
    }
    if (conflict) ++out.non_orientable;
    for (uint32_t t : comp.faces) {
      comp.turned += out.flipped[t];
      const auto& f = tris[t];
      const double s = dot(v[f[0]], cross(v[f[1]], v[f[2]]));
      comp.volume += out.flipped[t] ? -s : s;
    }
  }
  // A component is closed when each of its edges is used by an even number of its own faces.
  for (size_t e = 0; e < er.edges(); ++e) {
    const uint32_t rb = er.run[e], re = er.run[e + 1];
    for (uint32_t x = rb; x < re; ++x) {
      const int32_t c = component[half[x] / 3];
      uint32_t count = 0;
      bool first = true;  // count each component once per edge, at its first half-edge in the run
      for (uint32_t y = rb; y < re; ++y)
        if (component[half[y] / 3] == c) {
          first = first && y >= x;
          ++count;
        }
      if (first && count % 2) comps[size_t(c)].closed = false;
    }
  }
  // Whether closed component c lies inside an odd number of the other closed ones: the parity of a ray from
  // its lowest-x vertex (leftwards, in a direction that meets no edge in practice) through their faces.
  auto nested = [&](size_t c) {
    uint32_t low = tris[comps[c].faces[0]][0];
    for (uint32_t t : comps[c].faces)
      for (uint32_t k : tris[t])
        if (v[k].x < v[low].x) low = k;
    const Vec3 o = v[low], d{-1, 0.000123456789, 0.000987654321};
    bool inside = false;
    for (size_t other = 0; other < comps.size(); ++other) {
      if (other == c || !comps[other].closed) continue;
      for (uint32_t t : comps[other].faces) {
        const Vec3 a = v[tris[t][0]], b = v[tris[t][1]], e = v[tris[t][2]];
        // Moller-Trumbore.
        const Vec3 e1 = b - a, e2 = e - a, pv = cross(d, e2);
        const double det = dot(e1, pv);
        if (det == 0) continue;
        const Vec3 tv = o - a;
        const double uu = dot(tv, pv) / det;
        if (uu < 0 || uu > 1) continue;
        const Vec3 qv = cross(tv, e1);
        const double vv = dot(d, qv) / det;
        if (vv < 0 || uu + vv > 1) continue;
        if (dot(e2, qv) / det > 0) inside = !inside;
      }
    }
    return inside;
  };
  // Which way round each component goes. Open: as most of its faces were. Closed and not inside another:
  // outward. Closed inside another: a cavity (inward) and a part of an assembly (outward) are both right, so
  // as most of its faces were.
  for (size_t c = 0; c < comps.size(); ++c) {
    Component& comp = comps[c];
    const bool majority_reversed = 2 * comp.turned > comp.faces.size();
    bool reverse = majority_reversed;
    if (comp.closed && (comp.turned > 0 || comp.volume < 0) && !nested(c)) reverse = comp.volume < 0;
    if (reverse)
      for (uint32_t t : comp.faces) out.flipped[t] ^= 1;
  }
  for (uint8_t f : out.flipped) out.flips += f;
  return out;
}

}  // namespace voxshell

#include "voxelizer/orient_faces.h"

#include <algorithm>

namespace voxshell {

FaceOrientation orient_faces(const std::vector<Vec3>& v, const std::vector<std::array<uint32_t, 3>>& tris) {
  FaceOrientation out;
  const size_t nt = tris.size(), nv = v.size(), nh = 3 * nt;
  out.flipped.assign(nt, 0);
  // Half-edges grouped by their lower vertex (counting sort); the few in a group are matched by the other
  // end.
  std::vector<uint32_t> start(nv + 1, 0);
  auto ends = [&](uint32_t h) {
    const auto& t = tris[h / 3];
    return std::make_pair(t[h % 3], t[(h % 3 + 1) % 3]);
  };
  for (uint32_t h = 0; h < nh; ++h) ++start[std::min(ends(h).first, ends(h).second) + 1];
  for (size_t i = 0; i < nv; ++i) start[i + 1] += start[i];
  std::vector<uint32_t> half(nh), fill(start.begin(), start.end() - 1);
  for (uint32_t h = 0; h < nh; ++h) half[fill[std::min(ends(h).first, ends(h).second)]++] = h;
  // mate[h]: the other half-edge of a manifold edge, or none.
  constexpr uint32_t kNone = 0xFFFFFFFFu;
  std::vector<uint32_t> mate(nh, kNone);
  std::vector<uint8_t> closed_edge(nh, 0);
  for (size_t lo = 0; lo < nv; ++lo)
    for (uint32_t x = start[lo]; x < start[lo + 1]; ++x) {
      const auto [a0, a1] = ends(half[x]);
      if (a0 == a1) continue;
      const uint32_t hi = std::max(a0, a1);
      uint32_t count = 0, other = kNone;
      for (uint32_t y = start[lo]; y < start[lo + 1]; ++y) {
        const auto [b0, b1] = ends(half[y]);
        if (std::max(b0, b1) != hi || b0 == b1) continue;
        ++count;
        if (y != x) other = half[y];
      }
      if (count == 2) mate[half[x]] = other;
      closed_edge[half[x]] = count % 2 == 0;
    }
  // Breadth-first over manifold edges: a neighbour is consistent when it runs the shared edge the other way.
  std::vector<int32_t> component(nt, -1);
  std::vector<uint32_t> queue, members;
  for (uint32_t seed = 0; seed < nt; ++seed) {
    if (component[seed] >= 0) continue;
    const int32_t c = int32_t(seed);
    component[seed] = c;
    queue.assign(1, seed);
    members.clear();
    bool closed = true, conflict = false;
    for (size_t q = 0; q < queue.size(); ++q) {
      const uint32_t t = queue[q];
      members.push_back(t);
      for (uint32_t e = 0; e < 3; ++e) {
        const uint32_t h = 3 * t + e;
        if (ends(h).first != ends(h).second && !closed_edge[h]) closed = false;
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
    size_t turned = 0;
    for (uint32_t t : members) turned += out.flipped[t];
    if (turned == 0) continue;  // consistent as given
    bool reverse_all;
    if (closed) {
      double volume = 0;
      for (uint32_t t : members) {
        const auto& f = tris[t];
        const double s = dot(v[f[0]], cross(v[f[1]], v[f[2]]));
        volume += out.flipped[t] ? -s : s;
      }
      reverse_all = volume < 0;
    } else {
      reverse_all = 2 * turned > members.size();
    }
    if (reverse_all)
      for (uint32_t t : members) out.flipped[t] ^= 1;
  }
  for (uint8_t f : out.flipped) out.flips += f;
  return out;
}

}  // namespace voxshell

#include "voxelizer/pseudonormal_sign.h"

#include <algorithm>
#include <cmath>

namespace voxshell {

PseudonormalSign::PseudonormalSign(const std::vector<Vec3>& v, const std::vector<std::array<uint32_t, 3>>& tris,
                                   const std::vector<uint8_t>* flipped)
    : tris_(tris), face_n_(tris.size()), vertex_n_(v.size()), edge_n_(3 * tris.size()) {
  // Edges are matched through their lower vertex: every half-edge is listed under min(a, b) (counting sort), and
  // the few half-edges under one vertex are compared by their other end.
  const size_t nv = v.size(), nh = 3 * tris.size();
  std::vector<uint32_t> start(nv + 1, 0);
  for (const auto& tri : tris)
    for (int c = 0; c < 3; ++c) ++start[std::min(tri[c], tri[(c + 1) % 3]) + 1];
  for (size_t i = 0; i < nv; ++i) start[i + 1] += start[i];
  std::vector<uint32_t> half(nh), fill(start.begin(), start.end() - 1);
  for (size_t t = 0; t < tris.size(); ++t)
    for (int c = 0; c < 3; ++c) half[fill[std::min(tris[t][c], tris[t][(c + 1) % 3])]++] = uint32_t(3 * t + c);
  auto other_end = [&](uint32_t h) {
    const auto& tri = tris[h / 3];
    return std::max(tri[h % 3], tri[(h % 3 + 1) % 3]);
  };

  for (size_t t = 0; t < tris.size(); ++t) {
    const auto& tri = tris[t];
    const Vec3 n = cross(v[tri[1]] - v[tri[0]], v[tri[2]] - v[tri[0]]);
    const double len = norm(n);
    const Vec3 u = len > 0 ? n / (flipped && (*flipped)[t] ? -len : len) : Vec3{0, 0, 0};
    face_n_[t] = u;
    for (int c = 0; c < 3; ++c) {
      const Vec3 e1 = v[tri[(c + 1) % 3]] - v[tri[c]], e2 = v[tri[(c + 2) % 3]] - v[tri[c]];
      const double l1 = norm(e1), l2 = norm(e2);
      if (l1 > 0 && l2 > 0) {
        const double angle = std::acos(std::clamp(dot(e1, e2) / (l1 * l2), -1.0, 1.0));
        vertex_n_[tri[c]] += u * angle;
      }
    }
  }
  // Edge pseudonormal: the sum of the unit normals of every face on the edge. Each vertex's half-edges sorted by
  // their other end give one run per edge.
  for (size_t lo = 0; lo < nv; ++lo) {
    uint32_t* g = half.data() + start[lo];
    const uint32_t n = start[lo + 1] - start[lo];
    for (uint32_t i = 1; i < n; ++i)  // insertion sort: a vertex has a handful of edges
      for (uint32_t j = i; j > 0 && other_end(g[j - 1]) > other_end(g[j]); --j) std::swap(g[j - 1], g[j]);
    for (uint32_t i = 0; i < n;) {
      const uint32_t hi = other_end(g[i]);
      uint32_t j = i;
      Vec3 sum{0, 0, 0};
      for (; j < n && other_end(g[j]) == hi; ++j) sum += face_n_[g[j] / 3];
      for (uint32_t k = i; k < j; ++k) edge_n_[g[k]] = sum;
      if (hi != lo && (j - i) % 2) closed_ = false;
      i = j;
    }
  }
}

bool PseudonormalSign::inside(Vec3 p, Vec3 closest, uint32_t t, TriFeature f) const {
  Vec3 n;
  switch (f) {
    case TriFeature::kFace: n = face_n_[t]; break;
    case TriFeature::kVertA: n = vertex_n_[tris_[t][0]]; break;
    case TriFeature::kVertB: n = vertex_n_[tris_[t][1]]; break;
    case TriFeature::kVertC: n = vertex_n_[tris_[t][2]]; break;
    case TriFeature::kEdgeAB: n = edge_n_[3 * t + 0]; break;
    case TriFeature::kEdgeBC: n = edge_n_[3 * t + 1]; break;
    case TriFeature::kEdgeCA: n = edge_n_[3 * t + 2]; break;
  }
  return dot(p - closest, n) < 0;
}

}  // namespace voxshell

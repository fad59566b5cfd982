#include "voxelizer/pseudonormal_sign.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace voxshell {

PseudonormalSign::PseudonormalSign(const std::vector<Vec3>& v, const std::vector<std::array<uint32_t, 3>>& tris)
    : tris_(tris), face_n_(tris.size()), vertex_n_(v.size()), edge_n_(3 * tris.size()) {
  std::unordered_map<uint64_t, Vec3> edge_sum;
  edge_sum.reserve(tris.size() * 2);
  auto key = [](uint32_t a, uint32_t b) { return a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a); };
  for (size_t t = 0; t < tris.size(); ++t) {
    const auto& tri = tris[t];
    const Vec3 n = cross(v[tri[1]] - v[tri[0]], v[tri[2]] - v[tri[0]]);
    const double len = norm(n);
    const Vec3 u = len > 0 ? n / len : Vec3{0, 0, 0};
    face_n_[t] = u;
    for (int c = 0; c < 3; ++c) {
      const Vec3 e1 = v[tri[(c + 1) % 3]] - v[tri[c]], e2 = v[tri[(c + 2) % 3]] - v[tri[c]];
      const double l1 = norm(e1), l2 = norm(e2);
      if (l1 > 0 && l2 > 0) {
        const double angle = std::acos(std::clamp(dot(e1, e2) / (l1 * l2), -1.0, 1.0));
        vertex_n_[tri[c]] += u * angle;
      }
      edge_sum[key(tri[c], tri[(c + 1) % 3])] += u;
    }
  }
  for (size_t t = 0; t < tris.size(); ++t)
    for (int e = 0; e < 3; ++e) edge_n_[3 * t + e] = edge_sum[key(tris[t][e], tris[t][(e + 1) % 3])];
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

#include "voxelizer/pseudonormal_sign.h"

#include <algorithm>
#include <cmath>

#include "voxelizer/edge_runs.h"

namespace voxshell {

PseudonormalSign::PseudonormalSign(const std::vector<Vec3>& v,
                                   const std::vector<std::array<uint32_t, 3>>& tris,
                                   const std::vector<uint8_t>* flipped, const EdgeRuns* edges)
    : tris_(tris), face_n_(tris.size()), vertex_n_(v.size()), edge_n_(3 * tris.size()) {
  for (size_t t = 0; t < tris.size(); ++t) {
    const auto& tri = tris[t];
    const Vec3 n = cross(v[tri[1]] - v[tri[0]], v[tri[2]] - v[tri[0]]);
    const double len = norm(n);
    const Vec3 u = len > 0 ? n / (flipped && (*flipped)[t] ? -len : len) : Vec3{0, 0, 0};
    face_n_[t] = u;
    // Edge c runs from corner c to corner c + 1; a corner's two edges are its own and the previous one
    // reversed, whose length is the same to the bit.
    double len_e[3];
    for (int c = 0; c < 3; ++c) len_e[c] = norm(v[tri[(c + 1) % 3]] - v[tri[c]]);
    for (int c = 0; c < 3; ++c) {
      const Vec3 e1 = v[tri[(c + 1) % 3]] - v[tri[c]], e2 = v[tri[(c + 2) % 3]] - v[tri[c]];
      const double l1 = len_e[c], l2 = len_e[(c + 2) % 3];
      if (l1 > 0 && l2 > 0) {
        const double angle = std::acos(std::clamp(dot(e1, e2) / (l1 * l2), -1.0, 1.0));
        vertex_n_[tri[c]] += u * angle;
      }
    }
  }
  // Edge pseudonormal: the sum of the unit normals of every face on the edge. A surface whose every edge has
  // an even number of faces is closed (mod 2).
  EdgeRuns own;
  if (!edges) own = edge_runs(v.size(), tris);
  const EdgeRuns& er = edges ? *edges : own;
  for (size_t e = 0; e < er.edges(); ++e) {
    Vec3 sum{0, 0, 0};
    for (uint32_t k = er.run[e]; k < er.run[e + 1]; ++k) sum += face_n_[er.half[k] / 3];
    for (uint32_t k = er.run[e]; k < er.run[e + 1]; ++k) edge_n_[er.half[k]] = sum;
  }
  closed_ = er.closed_mod2();
}

bool PseudonormalSign::inside(Vec3 p, Vec3 closest, uint32_t t, TriFeature f) const {
  Vec3 n;
  switch (f) {
    case TriFeature::kFace:
      n = face_n_[t];
      break;
    case TriFeature::kVertA:
      n = vertex_n_[tris_[t][0]];
      break;
    case TriFeature::kVertB:
      n = vertex_n_[tris_[t][1]];
      break;
    case TriFeature::kVertC:
      n = vertex_n_[tris_[t][2]];
      break;
    case TriFeature::kEdgeAB:
      n = edge_n_[3 * t + 0];
      break;
    case TriFeature::kEdgeBC:
      n = edge_n_[3 * t + 1];
      break;
    case TriFeature::kEdgeCA:
      n = edge_n_[3 * t + 2];
      break;
  }
  return dot(p - closest, n) < 0;
}

}  // namespace voxshell

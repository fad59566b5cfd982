// The body of TriangleBvh::nearest_block() for one lane width, included once for each ISA by
// closest_triangle_block.cpp (see there): in a namespace that defines Ops (the lane type F, its mask type M,
// and their operations) and A (TriangleBvh::BlockAccess). Not a header: no include guard, by design.

template <class O>
VOXSHELL_INLINE typename O::F segment_d2(const typename O::F& qx, const typename O::F& qy,
                                         const typename O::F& qz, const float* e, float il2) {
  // Squared distance from the points to segment v + t e, t in [0, 1] (il2 = 1 / |e|^2, 0 for a point).
  typedef typename O::F F;
  const F ex = O::splat(e[0]), ey = O::splat(e[1]), ez = O::splat(e[2]);
  F t = (qx * ex + qy * ey + qz * ez) * O::splat(il2);
  t = O::min(O::max(t, O::splat(0.0f)), O::splat(1.0f));
  const F rx = qx - t * ex, ry = qy - t * ey, rz = qz - t * ez;
  return rx * rx + ry * ry + rz * rz;
}

VOXSHELL_INLINE void nearest_lanes(const TriangleBvh& bvh, const Vec3* p, uint32_t active,
                                   const double* limit2, const uint32_t* hints, int hint_count,
                                   TriangleBvh::Hit* out) {
  constexpr int W = Ops::W;
  typedef Ops::F F;
  typedef Ops::M M;
  constexpr int kMaxCandidates = 24;
  struct Candidate {
    uint32_t tri;
    float d2;
  };
  Candidate cand[W][kMaxCandidates];
  int ncand[W] = {};
  uint32_t overflow = 0;

  double scale = std::max(A::extent(bvh), 1.0);
  for (int l = 0; l < W; ++l) {
    out[l] = {limit2[l], TriangleBvh::kNone, {}, TriFeature::kFace};
    if (active >> l & 1) scale = std::max({scale, std::fabs(p[l].x), std::fabs(p[l].y), std::fabs(p[l].z)});
  }
  const auto& nodes = A::nodes(bvh);
  const auto& leaves = A::leaves(bvh);
  const auto& tri_f = A::tri_f(bvh);
  const auto& tris = bvh.triangles();
  if (nodes.empty() || !active) return;
  // M bounds the float error of any distance or bound below (a few ulps of the largest coordinate, as
  // coordinates are rounded to float once and every later operation works on differences of similar size).
  const float m2 = float(2.0 * std::ldexp(scale, -16));
  // The face region is taken only at least tau inside every edge: a sliver's two long edges are nearly the
  // same line, and a point on that line far beyond the sliver is within rounding of both, so a plain sign
  // test would call it inside and give it the (far smaller) plane distance. tau is several times the float
  // error of an edge test (a few ulps of the largest coordinate); a point inside but within tau of an edge
  // gets its edge distance instead, which is larger by at most tau, well inside the margin 2M.
  const F tau = Ops::splat(m2 * (1.0f / 16));

  alignas(64) float px_[W], py_[W], pz_[W], best2_[W], bestd_[W], thr_[W];
  float plo[3] = {FLT_MAX, FLT_MAX, FLT_MAX}, phi[3] = {-FLT_MAX, -FLT_MAX, -FLT_MAX};
  for (int l = 0; l < W; ++l) {
    const bool on = active >> l & 1;
    const Vec3 q = on ? p[l] : p[__builtin_ctz(active)];
    px_[l] = float(q.x), py_[l] = float(q.y), pz_[l] = float(q.z);
    // Best squared float distance so far; an inactive lane accepts nothing.
    best2_[l] = on ? (limit2[l] < 1e30 ? round_up_f(limit2[l]) : FLT_MAX) : -1.0f;
    if (on) {
      plo[0] = std::min(plo[0], px_[l]), plo[1] = std::min(plo[1], py_[l]), plo[2] = std::min(plo[2], pz_[l]);
      phi[0] = std::max(phi[0], px_[l]), phi[1] = std::max(phi[1], py_[l]), phi[2] = std::max(phi[2], pz_[l]);
    }
  }
  const F px = Ops::load(px_), py = Ops::load(py_), pz = Ops::load(pz_);
  F best2 = Ops::load(best2_);
  // bestd: the best distance; thr: the candidate threshold (bestd + 2M)^2; thr_node: the largest, for boxes.
  F bestd, thr;
  float thr_node = 0;
  auto refresh = [&]() __attribute__((always_inline)) {
    Ops::store(best2_, best2);
    thr_node = 0;
    for (int l = 0; l < W; ++l) {
      const float b2 = best2_[l];
      if (b2 < 0) {
        bestd_[l] = -FLT_MAX, thr_[l] = -1.0f;
      } else if (b2 >= FLT_MAX) {
        bestd_[l] = FLT_MAX, thr_[l] = FLT_MAX;
      } else {
        const float b = std::sqrt(b2) + m2;
        bestd_[l] = b - m2, thr_[l] = b * b;
      }
      thr_node = std::max(thr_node, thr_[l]);
    }
    bestd = Ops::load(bestd_);
    thr = Ops::load(thr_);
  };
  refresh();

  auto visit = [&](uint32_t i) __attribute__((always_inline)) {
    const auto& t = tri_f[i];
    // Cheap reject for all the points: farther than the threshold from the triangle's plane or bounding
    // sphere.
    const F ax = px - Ops::splat(t.v[0][0]), ay = py - Ops::splat(t.v[0][1]), az = pz - Ops::splat(t.v[0][2]);
    const F h = ax * Ops::splat(t.n[0]) + ay * Ops::splat(t.n[1]) + az * Ops::splat(t.n[2]);
    {
      const F cx = px - Ops::splat(t.center[0]), cy = py - Ops::splat(t.center[1]),
              cz = pz - Ops::splat(t.center[2]);
      const F dc2 = cx * cx + cy * cy + cz * cz;
      const F reach = bestd + Ops::splat(m2 + t.radius);
      if (!Ops::any(Ops::both(Ops::le(dc2, reach * reach), Ops::le(h * h, thr)))) return;
    }
    const F bx = px - Ops::splat(t.v[1][0]), by = py - Ops::splat(t.v[1][1]), bz = pz - Ops::splat(t.v[1][2]);
    const F cx = px - Ops::splat(t.v[2][0]), cy = py - Ops::splat(t.v[2][1]), cz = pz - Ops::splat(t.v[2][2]);
    const F s0 = ax * Ops::splat(t.m[0][0]) + ay * Ops::splat(t.m[0][1]) + az * Ops::splat(t.m[0][2]) -
                 Ops::splat(t.inside_off);
    const F s1 = bx * Ops::splat(t.m[1][0]) + by * Ops::splat(t.m[1][1]) + bz * Ops::splat(t.m[1][2]);
    const F s2 = cx * Ops::splat(t.m[2][0]) + cy * Ops::splat(t.m[2][1]) + cz * Ops::splat(t.m[2][2]);
    const M inside = Ops::both(Ops::both(Ops::ge(s0, tau), Ops::ge(s1, tau)), Ops::ge(s2, tau));
    const F edges = Ops::min(Ops::min(segment_d2<Ops>(ax, ay, az, t.e[0], t.il2[0]),
                                      segment_d2<Ops>(bx, by, bz, t.e[1], t.il2[1])),
                             segment_d2<Ops>(cx, cy, cz, t.e[2], t.il2[2]));
    const F d2 = Ops::select(inside, h * h, edges);
    const M keep = Ops::le(d2, thr);
    if (!Ops::any(keep)) return;
    for (int l = 0; l < W; ++l) {
      if (!Ops::lane(keep, l)) continue;
      if (ncand[l] == kMaxCandidates) {
        // Drop the candidates that the best has since overtaken; give up on the lane if none.
        int w = 0;
        for (int c = 0; c < ncand[l]; ++c)
          if (cand[l][c].d2 <= thr_[l]) cand[l][w++] = cand[l][c];
        ncand[l] = w;
        if (w == kMaxCandidates) {
          overflow |= 1u << l;
          continue;
        }
      }
      cand[l][ncand[l]++] = {i, d2[l]};
    }
    // A float distance below the best lowers the best; the candidates keep the exact decision for later.
    const M lower = Ops::lt(d2, best2);
    if (Ops::any(lower)) {
      best2 = Ops::select(lower, d2, best2);
      refresh();
    }
  };

  for (int k = 0; k < hint_count; ++k)
    if (hints[k] < tris.size()) visit(hints[k]);

  bvh4::Entry stack[256];
  int top = 0;
  stack[top++] = {0, 0.0f};
  while (top > 0) {
    const bvh4::Entry e = stack[--top];
    if (e.d2 > thr_node) continue;
    if (e.ref & A::kLeafBit) {
      const auto& leaf = leaves[e.ref & ~A::kLeafBit];
      for (uint32_t s = 0; s < leaf.count; ++s) visit(leaf.first + s);
      continue;
    }
    const auto& node = nodes[e.ref];
    float d2[4];
    bvh4::child_d2(node.lo, node.hi, plo, phi, d2);
    top = bvh4::push_children(node.child, d2, thr_node, stack, top);
  }

  // Double pass: the surviving candidates of each point, exactly.
  for (int l = 0; l < W; ++l) {
    if (!(active >> l & 1)) continue;
    if (overflow >> l & 1) {
      out[l] = bvh.nearest(p[l], limit2[l], hint_count ? hints[0] : TriangleBvh::kNone);
      continue;
    }
    for (int c = 0; c < ncand[l]; ++c) {
      if (cand[l][c].d2 > thr_[l]) continue;
      const uint32_t i = cand[l][c].tri;
      const Triangle& t = tris[i];
      const ClosestPoint cp = closest_on_triangle(p[l], t.a, t.b, t.c, t.degenerate);
      if (cp.dist2 < out[l].dist2 ||
          (cp.dist2 == out[l].dist2 && out[l].triangle != TriangleBvh::kNone && i < out[l].triangle))
        out[l] = {cp.dist2, i, cp.point, cp.feature};
    }
  }
}

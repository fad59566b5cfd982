#include "voxelizer/union_boundary.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <iterator>
#include <numeric>

#include "voxelizer/edge_runs.h"

namespace voxshell {
namespace {

// Clips a convex polygon to the half-space x[axis] >= bound (keep_above) or <= bound.
int clip(const Vec3* in, int n, Vec3* out, int axis, double bound, bool keep_above) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3& a = in[i];
    const Vec3& b = in[(i + 1) % n];
    const double da = keep_above ? a[axis] - bound : bound - a[axis];
    const double db = keep_above ? b[axis] - bound : bound - b[axis];
    if (da >= 0) out[m++] = a;
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      Vec3 p = a + (b - a) * t;
      p[axis] = bound;  // exactly on the plane
      out[m++] = p;
    }
  }
  return m;
}

// How far (voxels) the probes stand off a face; see union_boundary.h.
constexpr double kContact = 1e-3;

// A convex polygon in a triangle's plane, counter-clockwise about the triangle's normal. (A piece can have
// many sides: a bolt's faceted trace on a plate's face bounds one piece.)
using Piece = std::vector<Vec3>;

// The segment [p, q] where triangle u crosses the plane through p0 with normal nrm; false unless u has
// vertices strictly on both sides (touching and coplanar triangles do not cut).
bool trace(const Triangle& u, Vec3 p0, Vec3 nrm, Vec3& p, Vec3& q) {
  const Vec3 w[3] = {u.a, u.b, u.c};
  double d[3];
  for (int i = 0; i < 3; ++i) d[i] = dot(nrm, w[i] - p0);
  if (!((d[0] > 0 || d[1] > 0 || d[2] > 0) && (d[0] < 0 || d[1] < 0 || d[2] < 0))) return false;
  Vec3 pts[2];
  int m = 0;
  for (int i = 0; i < 3 && m < 2; ++i) {
    const int j = (i + 1) % 3;
    if (d[i] == 0)
      pts[m++] = w[i];
    else if (d[j] != 0 && (d[i] > 0) != (d[j] > 0))
      pts[m++] = w[i] + (w[j] - w[i]) * (d[i] / (d[i] - d[j]));
  }
  if (m < 2) return false;
  p = pts[0];
  q = pts[1];
  return true;
}

// True if the segment [p, q] (in the piece's plane) passes through the piece's interior.
bool crosses(const Piece& P, Vec3 nrm, Vec3 p, Vec3 q) {
  double t0 = 0, t1 = 1;
  const Vec3 dir = q - p;
  const size_t n = P.size();
  for (size_t j = 0; j < n; ++j) {
    const Vec3& a = P[j];
    const Vec3 inward = cross(nrm, P[(j + 1) % n] - a);
    const double num = dot(inward, p - a), den = dot(inward, dir);
    if (den == 0) {
      if (num <= 0) return false;
      continue;
    }
    const double t = -num / den;
    if (den > 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (!(t1 > t0)) return false;
  }
  return (t1 - t0) * norm(dir) > 1e-9;
}

// Splits P by the plane through p with normal m into the parts with s >= 0 (above) and s <= 0 (below).
void split(const Piece& P, Vec3 m, Vec3 p, Piece& above, Piece& below) {
  above.clear();
  below.clear();
  const size_t n = P.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec3& a = P[i];
    const Vec3& b = P[(i + 1) % n];
    const double sa = dot(m, a - p), sb = dot(m, b - p);
    if (sa >= 0) above.push_back(a);
    if (sa <= 0) below.push_back(a);
    if ((sa > 0 && sb < 0) || (sa < 0 && sb > 0)) {
      const Vec3 x = a + (b - a) * (sa / (sa - sb));
      above.push_back(x);
      below.push_back(x);
    }
  }
}

double twice_area(const Piece& P) {
  double a = 0;
  for (size_t i = 1; i + 1 < P.size(); ++i) a += norm(cross(P[i] - P[0], P[i + 1] - P[0]));
  return a;
}

// True if the piece covers some area of the unit voxel box at lo (Sutherland-Hodgman against its six planes).
bool covers(const Piece& P, Vec3 lo, std::vector<Vec3>& a, std::vector<Vec3>& b) {
  for (int axis = 0; axis < 3; ++axis) {
    double mn = HUGE_VAL, mx = -HUGE_VAL;
    for (const Vec3& v : P) {
      mn = std::min(mn, v[axis]);
      mx = std::max(mx, v[axis]);
    }
    if (mx <= lo[axis] || mn >= lo[axis] + 1.0) return false;
  }
  a.assign(P.begin(), P.end());
  int n = int(a.size());
  for (int axis = 0; axis < 3; ++axis) {
    b.resize(size_t(n) * 2 + 2);
    n = clip(a.data(), n, b.data(), axis, lo[axis], true);
    if (n < 3) return false;
    a.resize(size_t(n) * 2 + 2);
    n = clip(b.data(), n, a.data(), axis, lo[axis] + 1.0, false);
    if (n < 3) return false;
  }
  a.resize(size_t(n));
  return twice_area(a) > 1e-18;
}

}  // namespace

PartWinding::PartWinding(const std::vector<Vec3>& vertices,
                         const std::vector<std::array<uint32_t, 3>>& triangles,
                         const std::vector<uint32_t>& component) {
  uint32_t parts = 0;
  for (uint32_t c : component) parts = std::max(parts, c + 1);
  std::vector<std::vector<std::array<uint32_t, 3>>> tris(parts);
  for (size_t t = 0; t < triangles.size(); ++t) tris[component[t]].push_back(triangles[t]);
  lo_.assign(parts, {HUGE_VAL, HUGE_VAL, HUGE_VAL});
  hi_.assign(parts, {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL});
  Vec3 glo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, ghi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (uint32_t p = 0; p < parts; ++p) {
    for (const auto& t : tris[p])
      for (uint32_t v : t) {
        lo_[p] = vmin(lo_[p], vertices[v]);
        hi_[p] = vmax(hi_[p], vertices[v]);
      }
    glo = vmin(glo, lo_[p]);
    ghi = vmax(ghi, hi_[p]);
  }
  parts_.resize(parts);
  tbb::parallel_for(uint32_t(0), parts,
                    [&](uint32_t p) { parts_[p] = FastWindingNumber(vertices, tris[p]); });
  const Vec3 ext = ghi - glo;
  cell_ = std::max({ext.x, ext.y, ext.z, 1e-300}) / 32.0;
  origin_ = glo;
  for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, int(std::ceil(ext[a] / cell_)) + 1);
  cells_.resize(size_t(dims_[0]) * dims_[1] * dims_[2]);
  for (uint32_t p = 0; p < parts; ++p) {
    int c0[3], c1[3];
    for (int a = 0; a < 3; ++a) {
      c0[a] = std::clamp(int((lo_[p][a] - origin_[a]) / cell_), 0, dims_[a] - 1);
      c1[a] = std::clamp(int((hi_[p][a] - origin_[a]) / cell_), 0, dims_[a] - 1);
    }
    for (int z = c0[2]; z <= c1[2]; ++z)
      for (int y = c0[1]; y <= c1[1]; ++y)
        for (int x = c0[0]; x <= c1[0]; ++x)
          cells_[x + size_t(dims_[0]) * (y + size_t(dims_[1]) * z)].push_back(p);
  }
}

bool PartWinding::inside_other(Vec3 q, uint32_t own) const {
  int c[3];
  for (int a = 0; a < 3; ++a) {
    const double u = (q[a] - origin_[a]) / cell_;
    if (!(u >= 0 && u < dims_[a])) return false;  // outside every part's box
    c[a] = int(u);
  }
  // A closed part has winding number 0 outside its bounding box, so only parts whose box holds q are summed.
  for (uint32_t p : cells_[c[0] + size_t(dims_[0]) * (c[1] + size_t(dims_[1]) * c[2])]) {
    if (p == own) continue;
    if (q.x < lo_[p].x || q.y < lo_[p].y || q.z < lo_[p].z || q.x > hi_[p].x || q.y > hi_[p].y ||
        q.z > hi_[p].z)
      continue;
    if (parts_[p](q) >= 0.5) return true;
  }
  return false;
}

namespace {

// Triangles that share a voxel with another part's (non-degenerate) triangle: the only ones another part's
// surface can cross. hits are sorted by voxel.
std::vector<uint8_t> contested_triangles(const std::vector<Triangle>& tris,
                                         const std::vector<SurfaceHit>& hits,
                                         const std::vector<uint32_t>& component) {
  std::vector<uint8_t> contested(tris.size(), 0);
  for (size_t b = 0; b < hits.size();) {
    size_t e = b;
    uint32_t cmin = UINT32_MAX, cmax = 0;
    for (; e < hits.size() && hits[e].voxel == hits[b].voxel; ++e) {
      if (tris[hits[e].triangle].degenerate) continue;
      const uint32_t c = component[tris[hits[e].triangle].source];
      cmin = std::min(cmin, c);
      cmax = std::max(cmax, c);
    }
    if (cmin < cmax)
      for (size_t h = b; h < e; ++h) contested[hits[h].triangle] = 1;
    b = e;
  }
  return contested;
}

// Every hit of a contested triangle, with the range of its voxel's hits; sorted by triangle, then voxel.
struct Cell {
  uint32_t triangle;
  uint64_t voxel;
  size_t begin, end;
};
struct ContestedCells {
  std::vector<Cell> cells;
  std::vector<size_t> starts;  // triangle k's cells are cells[starts[k] .. starts[k + 1])
};
ContestedCells contested_cells(const std::vector<Triangle>& tris, const std::vector<SurfaceHit>& hits,
                               const std::vector<uint8_t>& contested) {
  ContestedCells out;
  for (size_t b = 0; b < hits.size();) {
    size_t e = b;
    while (e < hits.size() && hits[e].voxel == hits[b].voxel) ++e;
    for (size_t h = b; h < e; ++h)
      if (contested[hits[h].triangle] && !tris[hits[h].triangle].degenerate)
        out.cells.push_back({hits[h].triangle, hits[h].voxel, b, e});
    b = e;
  }
  tbb::parallel_sort(out.cells.begin(), out.cells.end(), [](const Cell& a, const Cell& b) {
    return a.triangle < b.triangle || (a.triangle == b.triangle && a.voxel < b.voxel);
  });
  for (size_t c = 0; c < out.cells.size(); ++c)
    if (c == 0 || out.cells[c].triangle != out.cells[c - 1].triangle) out.starts.push_back(c);
  out.starts.push_back(out.cells.size());
  return out;
}

// What one thread collects: kept fragments, the voxels that hold kept or buried surface, and scratch.
struct Local {
  std::vector<Triangle> prims;
  std::vector<uint64_t> kept_voxels, buried_voxels;
  std::vector<Piece> pieces, next;
  std::vector<uint32_t> others;
  std::vector<uint8_t> buried;
  std::vector<Vec3> a, b;
  uint64_t fragments = 0, buried_count = 0;
};

// The probe leaves the surface by kContact voxels along the face normal: a face that touches another part
// from outside, or lies within kContact of its inside, is buried.
struct Probe {
  const PartWinding& parts;
  const std::vector<uint32_t>& component;
  bool operator()(Vec3 point, const Triangle& t) const {
    const Vec3 normal = cross(t.b - t.a, t.c - t.a);
    return parts.inside_other(point + normal * (kContact / norm(normal)),
                              component[t.source]);  // true: buried
  }
};

// One contested triangle (the cells [c0, c1) are its own): split along the trace of every other part's
// triangle that shares a voxel with it, taken on the plane of the probes (kContact above the face) and
// brought down onto it, so that no piece is crossed; each piece classified by one probe at its centroid; the
// kept pieces fanned into L.prims; each of its voxels recorded as holding kept and/or buried surface.
void split_and_classify(const GridSpec& g, const std::vector<Triangle>& tris,
                        const std::vector<SurfaceHit>& hits, const std::vector<uint32_t>& component,
                        const ContestedCells& cc, size_t c0, size_t c1, const Probe& probe, Local& L) {
  const std::vector<Cell>& cells = cc.cells;
  const Triangle& t = tris[cells[c0].triangle];
  const uint32_t own = component[t.source];
  L.others.clear();
  for (size_t c = c0; c < c1; ++c)
    for (size_t o = cells[c].begin; o < cells[c].end; ++o) {
      const uint32_t u = hits[o].triangle;
      if (!tris[u].degenerate && component[tris[u].source] != own) L.others.push_back(u);
    }
  std::sort(L.others.begin(), L.others.end());
  L.others.erase(std::unique(L.others.begin(), L.others.end()), L.others.end());
  Vec3 nrm = cross(t.b - t.a, t.c - t.a);
  nrm = nrm / norm(nrm);
  L.pieces.assign(1, Piece{t.a, t.b, t.c});
  Piece up, down;
  for (uint32_t ui : L.others) {
    // The trace on the plane the probes lie in, kContact above the face, brought down onto the face: the
    // probe's answer is then the same all over each piece.
    Vec3 p, q;
    if (!trace(tris[ui], t.a + nrm * kContact, nrm, p, q)) continue;
    p -= nrm * kContact;
    q -= nrm * kContact;
    const Vec3 m = cross(q - p, nrm);
    L.next.clear();
    for (Piece& P : L.pieces) {
      if (!crosses(P, nrm, p, q)) {
        L.next.push_back(std::move(P));
        continue;
      }
      split(P, m, p, up, down);
      for (Piece* s : {&up, &down})
        if (s->size() >= 3 && twice_area(*s) > 1e-18) L.next.push_back(*s);
    }
    L.pieces.swap(L.next);
  }
  L.buried.resize(L.pieces.size());
  for (size_t i = 0; i < L.pieces.size(); ++i) {
    const Piece& P = L.pieces[i];
    Vec3 centroid{0, 0, 0};
    for (const Vec3& v : P) centroid += v;
    centroid = centroid / double(P.size());
    L.buried[i] = probe(centroid, t);
    ++L.fragments;
    L.buried_count += L.buried[i];
    if (L.buried[i]) continue;
    for (size_t k = 1; k + 1 < P.size(); ++k) {
      Triangle f{P[0], P[k], P[k + 1], t.source, false};
      f.degenerate = is_degenerate(f.a, f.b, f.c);
      L.prims.push_back(f);
    }
  }
  for (size_t c = c0; c < c1; ++c) {
    const Vec3 lo = g.corner_local(cells[c].voxel);
    bool kept = false, buried = false;
    for (size_t i = 0; i < L.pieces.size() && !(kept && buried); ++i) {
      if ((L.buried[i] ? buried : kept) || !covers(L.pieces[i], lo, L.a, L.b)) continue;
      (L.buried[i] ? buried : kept) = true;
    }
    if (kept) L.kept_voxels.push_back(cells[c].voxel);
    if (buried) L.buried_voxels.push_back(cells[c].voxel);
  }
}

// The whole triangles kept, then every thread's fragments in the order of their faces; the buried voxels:
// those that hold buried surface and no kept.
UnionBoundary assemble(const std::vector<Triangle>& tris, const std::vector<uint8_t>& contested,
                       const std::vector<uint8_t>& buried_tri,
                       tbb::enumerable_thread_specific<Local>& locals) {
  UnionBoundary out;
  for (size_t t = 0; t < tris.size(); ++t) {
    out.contested_triangles += contested[t];
    if (!contested[t] && !tris[t].degenerate && !buried_tri[t]) out.primitives.push_back(tris[t]);
  }
  std::vector<uint64_t> kept, buried;
  const size_t whole = out.primitives.size();
  for (auto& L : locals) {
    out.primitives.insert(out.primitives.end(), L.prims.begin(), L.prims.end());
    kept.insert(kept.end(), L.kept_voxels.begin(), L.kept_voxels.end());
    buried.insert(buried.end(), L.buried_voxels.begin(), L.buried_voxels.end());
    out.fragments += L.fragments;
    out.buried_fragments += L.buried_count;
  }
  // The threads' lists come in no fixed order; each face's pieces were made by one task, in order. Sorted by
  // face, the primitives (and so the tree's tie-breaks between equidistant triangles) are the same every run.
  std::stable_sort(out.primitives.begin() + ptrdiff_t(whole), out.primitives.end(),
                   [](const Triangle& x, const Triangle& y) { return x.source < y.source; });
  for (auto* list : {&kept, &buried}) {
    tbb::parallel_sort(list->begin(), list->end());
    list->erase(std::unique(list->begin(), list->end()), list->end());
  }
  std::set_difference(buried.begin(), buried.end(), kept.begin(), kept.end(),
                      std::back_inserter(out.buried_voxels));
  return out;
}

}  // namespace

StatusOr<UnionBoundary> union_boundary(const GridSpec& g, const std::vector<Triangle>& tris,
                                       std::vector<SurfaceHit>& hits, const std::vector<uint32_t>& component,
                                       const PartWinding& parts, Progress& progress) {
  progress.stage("union boundary", hits.size());
  // Voxels that triangles of two or more parts touch, and the triangles that touch such a voxel.
  tbb::parallel_sort(hits.begin(), hits.end(), [](const SurfaceHit& a, const SurfaceHit& b) {
    return a.voxel < b.voxel || (a.voxel == b.voxel && a.triangle < b.triangle);
  });
  const std::vector<uint8_t> contested = contested_triangles(tris, hits, component);
  const Probe probe{parts, component};
  // Whole triangles first.
  std::vector<uint8_t> buried_tri(tris.size(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, tris.size(), 256),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t t = r.begin(); t != r.end(); ++t)
                        if (!contested[t] && !tris[t].degenerate)
                          buried_tri[t] = probe((tris[t].a + tris[t].b + tris[t].c) / 3.0, tris[t]);
                    });
  const ContestedCells cc = contested_cells(tris, hits, contested);
  tbb::enumerable_thread_specific<Local> locals;
  // Uncontested triangles: each voxel they touch holds kept or buried surface.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, hits.size(), 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      Local& L = locals.local();
                      for (size_t h = r.begin(); h != r.end(); ++h) {
                        const uint32_t ti = hits[h].triangle;
                        if (contested[ti] || tris[ti].degenerate) continue;
                        (buried_tri[ti] ? L.buried_voxels : L.kept_voxels).push_back(hits[h].voxel);
                      }
                      progress.advance(r.size());
                    });
  if (progress.cancelled()) return Status{Code::kCancelled, "cancelled while classifying buried faces"};
  progress.stage("union boundary: crossed faces", cc.starts.size() - 1);
  // Contested triangles: every other part's surface that crosses one touches a voxel the triangle touches.
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, cc.starts.size() - 1, 16), [&](const tbb::blocked_range<size_t>& r) {
        Local& L = locals.local();
        for (size_t tg = r.begin(); tg != r.end(); ++tg)
          split_and_classify(g, tris, hits, component, cc, cc.starts[tg], cc.starts[tg + 1], probe, L);
        progress.advance(r.size());
      });
  if (progress.cancelled()) return Status{Code::kCancelled, "cancelled while classifying buried faces"};
  return assemble(tris, contested, buried_tri, locals);
}

namespace {

// Union-find over n elements (path halving), labelled 0, 1, ... in order of first appearance.
struct DisjointSets {
  std::vector<uint32_t> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[b] = a;
  }
  // The label of element_of(t)'s set for t < count.
  template <class ElementOf>
  std::vector<uint32_t> labels(size_t count, ElementOf element_of) {
    std::vector<uint32_t> id(parent.size(), UINT32_MAX), out(count);
    uint32_t next = 0;
    for (size_t t = 0; t < count; ++t) {
      const uint32_t r = find(element_of(t));
      if (id[r] == UINT32_MAX) id[r] = next++;
      out[t] = id[r];
    }
    return out;
  }
};

// Components through shared vertices: cheaper than triangle_components (no edges), and coarser.
std::vector<uint32_t> vertex_components(size_t vertex_count,
                                        const std::vector<std::array<uint32_t, 3>>& triangles) {
  DisjointSets sets(vertex_count);
  for (const auto& t : triangles) sets.unite(t[0], t[1]), sets.unite(t[0], t[2]);
  return sets.labels(triangles.size(), [&](size_t t) { return triangles[t][0]; });
}

}  // namespace

std::vector<uint32_t> triangle_components(size_t vertex_count,
                                          const std::vector<std::array<uint32_t, 3>>& triangles) {
  DisjointSets sets(triangles.size());
  // Only an edge with exactly two faces joins them: parts of an assembly that touch along an edge (a
  // non-manifold edge, four faces) or at a vertex stay apart.
  const EdgeRuns edges = edge_runs(vertex_count, triangles);
  for (size_t e = 0; e < edges.edges(); ++e)
    if (edges.run[e + 1] - edges.run[e] == 2)
      sets.unite(edges.half[edges.run[e]] / 3, edges.half[edges.run[e] + 1] / 3);
  return sets.labels(triangles.size(), [](size_t t) { return uint32_t(t); });
}

bool has_overlapping_components(const std::vector<Vec3>& vertices,
                                const std::vector<std::array<uint32_t, 3>>& triangles) {
  // Through shared vertices, so that a single connected mesh costs no edge analysis (this runs before every
  // voxelization); parts joined only at an edge or a vertex need --union on.
  const std::vector<uint32_t> comp = vertex_components(vertices.size(), triangles);
  if (std::all_of(comp.begin(), comp.end(), [](uint32_t c) { return c == 0; })) return false;  // one part
  struct Box {
    Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  };
  std::vector<Box> boxes;
  for (size_t t = 0; t < triangles.size(); ++t) {
    if (comp[t] >= boxes.size()) boxes.resize(comp[t] + 1);
    for (uint32_t v : triangles[t]) {
      boxes[comp[t]].lo = vmin(boxes[comp[t]].lo, vertices[v]);
      boxes[comp[t]].hi = vmax(boxes[comp[t]].hi, vertices[v]);
    }
  }
  if (boxes.size() < 2) return false;
  std::sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) { return a.lo.x < b.lo.x; });
  // Sweep along x; boxes that merely touch do not count as overlapping.
  for (size_t i = 0; i < boxes.size(); ++i)
    for (size_t j = i + 1; j < boxes.size() && boxes[j].lo.x < boxes[i].hi.x; ++j)
      if (boxes[j].lo.y < boxes[i].hi.y && boxes[i].lo.y < boxes[j].hi.y && boxes[j].lo.z < boxes[i].hi.z &&
          boxes[i].lo.z < boxes[j].hi.z)
        return true;
  return false;
}

}  // namespace voxshell

#include "voxelizer/union_boundary.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <iterator>
#include <numeric>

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

}  // namespace

PartWinding::PartWinding(const std::vector<Vec3>& vertices, const std::vector<std::array<uint32_t, 3>>& triangles,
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
  tbb::parallel_for(uint32_t(0), parts, [&](uint32_t p) { parts_[p] = FastWindingNumber(vertices, tris[p]); });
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
        for (int x = c0[0]; x <= c1[0]; ++x) cells_[x + size_t(dims_[0]) * (y + size_t(dims_[1]) * z)].push_back(p);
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
    if (q.x < lo_[p].x || q.y < lo_[p].y || q.z < lo_[p].z || q.x > hi_[p].x || q.y > hi_[p].y || q.z > hi_[p].z)
      continue;
    if (parts_[p](q) >= 0.5) return true;
  }
  return false;
}

StatusOr<UnionBoundary> union_boundary(const GridSpec& g, const std::vector<Triangle>& tris,
                                       std::vector<SurfaceHit>& hits, const std::vector<uint32_t>& component,
                                       const PartWinding& parts, Progress& progress) {
  progress.stage("union boundary", hits.size());
  // Voxels that triangles of two or more parts touch, and the triangles that touch such a voxel.
  tbb::parallel_sort(hits.begin(), hits.end(), [](const SurfaceHit& a, const SurfaceHit& b) {
    return a.voxel < b.voxel || (a.voxel == b.voxel && a.triangle < b.triangle);
  });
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
  auto probe = [&](Vec3 point, const Triangle& t) {
    const Vec3 normal = cross(t.b - t.a, t.c - t.a);
    return parts.inside_other(point + normal * (1e-3 / norm(normal)), component[t.source]);  // true: buried
  };
  // Whole triangles first.
  std::vector<uint8_t> buried_tri(tris.size(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, tris.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t t = r.begin(); t != r.end(); ++t)
      if (!contested[t] && !tris[t].degenerate) buried_tri[t] = probe((tris[t].a + tris[t].b + tris[t].c) / 3.0, tris[t]);
  });

  struct Local {
    std::vector<Triangle> prims;
    std::vector<uint64_t> kept_voxels, buried_voxels;
    uint64_t fragments = 0, buried = 0;
  };
  tbb::enumerable_thread_specific<Local> locals;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, hits.size(), 512), [&](const tbb::blocked_range<size_t>& r) {
    Local& L = locals.local();
    for (size_t h = r.begin(); h != r.end(); ++h) {
      const uint32_t ti = hits[h].triangle;
      const Triangle& t = tris[ti];
      if (t.degenerate) continue;
      const uint64_t v = hits[h].voxel;
      if (!contested[ti]) {
        (buried_tri[ti] ? L.buried_voxels : L.kept_voxels).push_back(v);
        continue;
      }
      const Vec3 lo = g.corner_local(v);
      Vec3 a[12], b[12];
      a[0] = t.a;
      a[1] = t.b;
      a[2] = t.c;
      int n = 3;
      for (int axis = 0; axis < 3 && n >= 3; ++axis) {
        n = clip(a, n, b, axis, lo[axis], true);
        if (n < 3) break;
        n = clip(b, n, a, axis, lo[axis] + 1.0, false);
      }
      if (n < 3) continue;
      Vec3 centroid{0, 0, 0};
      double area2 = 0;
      for (int i = 1; i + 1 < n; ++i) area2 += norm(cross(a[i] - a[0], a[i + 1] - a[0]));
      if (!(area2 > 1e-18)) continue;  // the triangle only touches this voxel's box
      for (int i = 0; i < n; ++i) centroid += a[i];
      centroid = centroid / double(n);
      ++L.fragments;
      if (probe(centroid, t)) {
        ++L.buried;
        L.buried_voxels.push_back(v);
        continue;
      }
      for (int i = 1; i + 1 < n; ++i) {
        Triangle f{a[0], a[i], a[i + 1], t.source, false};
        f.degenerate = is_degenerate(f.a, f.b, f.c);
        L.prims.push_back(f);
      }
      L.kept_voxels.push_back(v);
    }
    progress.advance(r.size());
  });
  if (progress.cancelled()) return Status{Code::kCancelled, "cancelled while classifying buried faces"};
  UnionBoundary out;
  for (size_t t = 0; t < tris.size(); ++t) {
    out.contested_triangles += contested[t];
    if (!contested[t] && !tris[t].degenerate && !buried_tri[t]) out.primitives.push_back(tris[t]);
  }
  std::vector<uint64_t> kept, buried;
  for (auto& L : locals) {
    out.primitives.insert(out.primitives.end(), L.prims.begin(), L.prims.end());
    kept.insert(kept.end(), L.kept_voxels.begin(), L.kept_voxels.end());
    buried.insert(buried.end(), L.buried_voxels.begin(), L.buried_voxels.end());
    out.fragments += L.fragments;
    out.buried_fragments += L.buried;
  }
  for (auto* list : {&kept, &buried}) {
    tbb::parallel_sort(list->begin(), list->end());
    list->erase(std::unique(list->begin(), list->end()), list->end());
  }
  std::set_difference(buried.begin(), buried.end(), kept.begin(), kept.end(), std::back_inserter(out.buried_voxels));
  return out;
}

std::vector<uint32_t> triangle_components(size_t vertex_count, const std::vector<std::array<uint32_t, 3>>& triangles) {
  std::vector<uint32_t> parent(vertex_count);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : triangles) {
    const uint32_t r0 = find(t[0]);
    for (int c = 1; c < 3; ++c) {
      const uint32_t r = find(t[c]);
      if (r != r0) parent[r] = r0;
    }
  }
  std::vector<uint32_t> id(vertex_count, UINT32_MAX), out(triangles.size());
  uint32_t next = 0;
  for (size_t t = 0; t < triangles.size(); ++t) {
    const uint32_t r = find(triangles[t][0]);
    if (id[r] == UINT32_MAX) id[r] = next++;
    out[t] = id[r];
  }
  return out;
}

bool has_overlapping_components(const std::vector<Vec3>& vertices,
                                const std::vector<std::array<uint32_t, 3>>& triangles) {
  const std::vector<uint32_t> comp = triangle_components(vertices.size(), triangles);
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

#include "voxelizer/voxelize.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>

#include "voxelizer/chamfer_distance.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/euclidean_distance_transform.h"
#include "voxelizer/fast_winding_number.h"
#include "voxelizer/flood_fill.h"
#include "voxelizer/grid.h"
#include "voxelizer/pseudonormal_sign.h"
#include "voxelizer/scan_convert.h"
#include "voxelizer/union_boundary.h"
#include "voxelizer/voxel_state.h"

namespace voxshell {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

uint64_t available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  uint64_t kb = 0;
  while (in >> key >> kb) {
    if (key == "MemAvailable:") return kb * 1024;
    in.ignore(256, '\n');
  }
  return uint64_t(8) << 30;
}

std::string gib(uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f GiB", double(bytes) / double(1ull << 30));
  return buf;
}

class StageClock {
 public:
  explicit StageClock(VoxelizeReport& r) : r_(r), t_(std::chrono::steady_clock::now()) {}
  void lap(const char* name) {
    auto now = std::chrono::steady_clock::now();
    r_.stage_seconds.emplace_back(name, std::chrono::duration<double>(now - t_).count());
    t_ = now;
  }

 private:
  VoxelizeReport& r_;
  std::chrono::steady_clock::time_point t_;
};

// Marks every voxel within Chebyshev distance r of a marked voxel: three separable 1D dilations.
void dilate_chebyshev(const GridSpec& g, std::vector<uint8_t>& mask, int r) {
  const int64_t strides[3] = {1, int64_t(g.nx), int64_t(g.nx) * g.ny};
  const int dims[3] = {int(g.nx), int(g.ny), int(g.nz)};
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = axis == 0 ? 1 : 0, a2 = axis == 2 ? 1 : 2, len = dims[axis];  // neighbouring lines share cache lines
    const size_t lines = size_t(dims[a1]) * dims[a2];
    tbb::parallel_for(tbb::blocked_range<size_t>(0, lines, 256), [&](const tbb::blocked_range<size_t>& br) {
      std::vector<int> dist(static_cast<size_t>(len));
      for (size_t line = br.begin(); line != br.end(); ++line) {
        const int64_t base = int64_t(line % dims[a1]) * strides[a1] + int64_t(line / dims[a1]) * strides[a2];
        const int64_t s = strides[axis];
        int last = -(1 << 29);
        for (int q = 0; q < len; ++q) {
          if (mask[size_t(base + q * s)]) last = q;
          dist[q] = q - last;
        }
        last = 1 << 29;
        for (int q = len - 1; q >= 0; --q) {
          if (mask[size_t(base + q * s)]) last = q;
          dist[q] = std::min(dist[q], last - q);
        }
        for (int q = 0; q < len; ++q)
          if (dist[q] <= r) mask[size_t(base + q * s)] = 1;
      }
    });
  }
}

}  // namespace

const char* method_name(vs_method m) {
  switch (m) {
    case VS_METHOD_EXACT: return "exact";
    case VS_METHOD_CHAMFER: return "chamfer";
    case VS_METHOD_CHAMFER5: return "chamfer5";
    case VS_METHOD_EDT: return "edt";
  }
  return "unknown";
}

bool parse_method(const std::string& s, vs_method* m) {
  for (vs_method c : {VS_METHOD_EXACT, VS_METHOD_CHAMFER, VS_METHOD_CHAMFER5, VS_METHOD_EDT})
    if (s == method_name(c)) {
      *m = c;
      return true;
    }
  return false;
}

uint64_t estimate_memory(uint64_t voxels, uint64_t triangles, vs_method method, bool union_mode) {
  // state 1 + classes 1 + values 4 + encoded output up to 4.25 bytes a voxel (+ the span fill's stack).
  double per_voxel = 11.25;
  if (method == VS_METHOD_EXACT) per_voxel += 1;  // exterior band mask
  if (method == VS_METHOD_CHAMFER || method == VS_METHOD_CHAMFER5) per_voxel += 4;
  if (method == VS_METHOD_EDT) per_voxel += 8;
  if (union_mode) per_voxel += 2;
  // Mesh copies, BVH and winding-number tree.
  const double per_triangle = union_mode ? 2000 : 600;
  return uint64_t(per_voxel * double(voxels) + per_triangle * double(triangles)) + (64u << 20);
}

StatusOr<VoxmapData> voxelize(const TriangleMesh& mesh, const VoxelizeOptions& opt, VoxelizeReport* report) {
  VoxelizeReport local_report;
  VoxelizeReport& rep = report ? *report : local_report;
  StageClock clock(rep);
  Progress progress(opt.progress);

  if (!std::isfinite(opt.band_out) || opt.band_out < 0)
    return Status{Code::kInvalidInput, "--band-out must be a finite number of voxels >= 0"};
  if (std::isnan(opt.band_in) || std::isinf(opt.band_in))
    return Status{Code::kInvalidInput, "--band-in must be a finite number of voxels"};
  if (mesh.triangles.empty()) return Status{Code::kInvalidInput, "the mesh has no triangles"};
  const int margin = int(std::ceil(opt.band_out)) + 1;
  auto grid_or = make_grid(mesh.bbox_min(), mesh.bbox_max(), opt.voxel_size, opt.resolution, margin);
  if (!grid_or.ok()) return grid_or.status();
  const GridSpec g = grid_or.value();
  const size_t n = g.count();
  const bool use_union = opt.union_mode == UnionMode::kOn ||
                         (opt.union_mode == UnionMode::kAuto &&
                          has_overlapping_components(mesh.vertices, mesh.triangles));
  rep.union_used = use_union;
  rep.memory_estimate = estimate_memory(n, mesh.triangles.size(), opt.method, use_union);
  const uint64_t limit = opt.max_memory ? opt.max_memory : uint64_t(double(available_memory()) * 0.9);
  if (rep.memory_estimate > limit) {
    return Status{Code::kTooLarge, "the grid " + std::to_string(g.nx) + "x" + std::to_string(g.ny) + "x" +
                                       std::to_string(g.nz) + " (" + std::to_string(n) + " voxels) needs about " +
                                       gib(rep.memory_estimate) + " but only " + gib(limit) +
                                       " are available; use a larger --voxel-size or a smaller --resolution"};
  }
  const double band_in = opt.band_in;  // voxels, negative = unlimited
  const double band_out = opt.band_out;
  const double in_clamp = band_in < 0 ? kInf : band_in;

  // Grid-local geometry, double precision.
  std::vector<Vec3> lv(mesh.vertices.size());
  for (size_t i = 0; i < lv.size(); ++i) lv[i] = g.to_local(mesh.vertices[i]);
  std::vector<Triangle> tris(mesh.triangles.size());
  for (size_t t = 0; t < tris.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    tris[t] = {lv[tri[0]], lv[tri[1]], lv[tri[2]], uint32_t(t), false};
    tris[t].degenerate = is_degenerate(tris[t].a, tris[t].b, tris[t].c);
  }

  std::vector<uint8_t> state(n, kOpen);
  std::vector<SurfaceHit> hits;
  if (Status s = scan_convert(g, tris, state, use_union ? &hits : nullptr, progress); !s.ok()) return s;
  clock.lap("scan conversion");

  std::unique_ptr<FastWindingNumber> fwn;
  auto winding = [&]() -> const FastWindingNumber& {
    if (!fwn) fwn = std::make_unique<FastWindingNumber>(lv, mesh.triangles);
    return *fwn;
  };

  if (opt.sign == SignMode::kFlood) {
    flood_fill_exterior(g, state);
    clock.lap("flood fill");
  }

  std::vector<Triangle> prims;
  std::unique_ptr<PartWinding> parts;
  if (use_union) {
    const std::vector<uint32_t> component = triangle_components(mesh.vertices.size(), mesh.triangles);
    parts = std::make_unique<PartWinding>(lv, mesh.triangles, component);
    auto ub = union_boundary(g, tris, hits, component, *parts, progress);
    if (!ub.ok()) return ub.status();
    hits.clear();
    hits.shrink_to_fit();
    prims = std::move(ub->primitives);
    for (uint64_t v : ub->buried_voxels) state[v] = kOpen;  // buried: interior of the union
    rep.buried_surface_voxels = ub->buried_voxels.size();
    rep.contested_triangles = ub->contested_triangles;
    rep.union_fragments = ub->fragments;
    clock.lap("union boundary");
    if (prims.empty()) return Status{Code::kInvalidInput, "every face of the mesh is buried inside another part"};
  } else {
    prims = std::move(tris);
  }
  tris = {};
  const TriangleBvh bvh(std::move(prims));
  clock.lap("bvh");

  if (opt.sign == SignMode::kFlood) {
    // Leak check: the flood fill leaks through holes; compare it with the winding number on a sample.
    const size_t stride = std::max<size_t>(1, n / 4000);
    std::vector<size_t> sample;
    for (size_t v = stride / 2; v < n; v += stride)
      if (state[v] != kSurface) sample.push_back(v);
    std::atomic<uint64_t> mismatches{0};
    const FastWindingNumber& w = winding();
    tbb::parallel_for(tbb::blocked_range<size_t>(0, sample.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t s = r.begin(); s != r.end(); ++s) {
        const size_t v = sample[s];
        const Vec3 p = g.corner_local(v) + Vec3{0.5, 0.5, 0.5};
        const double wn = w(p);
        const bool flood_inside = state[v] == kOpen;
        // Margins of 0.1 around 1/2 absorb the fast winding number's far-field error; across large holes the
        // interior of a shape has w of only 0.7 to 0.9.
        if ((flood_inside && wn < 0.4) || (!flood_inside && wn > 0.6)) mismatches.fetch_add(1);
      }
    });
    rep.leak_samples = sample.size();
    rep.leak_mismatches = mismatches.load();
    if (rep.leak_mismatches > std::max<uint64_t>(2, rep.leak_samples / 500)) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "the exterior flood fill disagrees with the winding number on %.1f%% of %llu sampled voxels: "
                    "the surface has holes or is not closed; rerun with --sign winding",
                    100.0 * double(rep.leak_mismatches) / double(rep.leak_samples),
                    (unsigned long long)rep.leak_samples);
      rep.warnings.push_back(buf);
    }
    clock.lap("leak check");
  } else {
    const FastWindingNumber& w = winding();
    progress.stage("winding numbers", g.nz);
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, g.nz), [&](const tbb::blocked_range<uint32_t>& r) {
      for (uint32_t k = r.begin(); k != r.end(); ++k) {
        for (uint32_t j = 0; j < g.ny; ++j)
          for (uint32_t i = 0; i < g.nx; ++i) {
            const size_t v = g.index(i, j, k);
            if (state[v] == kSurface) continue;
            state[v] = w(Vec3{i + 0.5, j + 0.5, k + 0.5}) >= 0.5 ? kOpen : kExterior;
          }
        if (!progress.advance(1)) return;
      }
    });
    if (progress.cancelled()) return Status{Code::kCancelled, "cancelled during the winding-number pass"};
    clock.lap("winding numbers");
  }

  // Surface voxels: which side of the surface their centre is on.
  std::unique_ptr<PseudonormalSign> pseudo;
  if (opt.sign == SignMode::kFlood && !use_union) pseudo = std::make_unique<PseudonormalSign>(lv, mesh.triangles);
  const FastWindingNumber* wsign = pseudo || parts ? nullptr : &winding();
  auto surface_inside = [&](Vec3 p, const TriangleBvh::Hit& hit) {
    if (hit.dist2 == 0) return true;
    if (pseudo) return pseudo->inside(p, hit.point, bvh.triangles()[hit.triangle].source, hit.feature);
    if (parts) return parts->inside_any(p);
    return (*wsign)(p) >= 0.5;
  };

  VoxmapData out;
  out.dims[0] = g.nx;
  out.dims[1] = g.ny;
  out.dims[2] = g.nz;
  out.origin = g.origin;
  out.voxel_size = g.voxel_size;
  out.method = opt.method;
  out.sign_mode = opt.sign == SignMode::kFlood ? VS_SIGN_FLOOD : VS_SIGN_WINDING;
  out.band_in = band_in;
  out.band_out = band_out;
  out.source_hash = mesh.source_hash;
  out.values.assign(n, float(-band_out * g.voxel_size));
  std::vector<float>& values = out.values;
  const double h = g.voxel_size;
  auto store = [&](size_t v, double d_voxels, bool inside) {
    values[v] = float(inside ? std::min(d_voxels, in_clamp) * h : -std::min(d_voxels, band_out) * h);
  };
  const size_t rows = size_t(g.ny) * g.nz;

  if (opt.method == VS_METHOD_EXACT) {
    std::vector<uint8_t> band(n, 0);
    for (size_t v = 0; v < n; ++v) band[v] = state[v] == kSurface;
    dilate_chebyshev(g, band, int(std::ceil(band_out + 0.5)));
    clock.lap("exterior band");
    progress.stage("exact distance", rows);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 4), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t row = r.begin(); row != r.end(); ++row) {
        const uint32_t j = uint32_t(row % g.ny), k = uint32_t(row / g.ny);
        uint32_t hint = TriangleBvh::kNone;
        for (uint32_t i = 0; i < g.nx; ++i) {
          const size_t v = g.index(i, j, k);
          const uint8_t st = state[v];
          if (st == kExterior && !band[v]) continue;
          const Vec3 p{i + 0.5, j + 0.5, k + 0.5};
          const double lim = st == kSurface ? kInf : (st == kExterior ? band_out : in_clamp);
          const TriangleBvh::Hit hit = bvh.nearest(p, lim == kInf ? kInf : lim * lim, hint);
          if (hit.triangle == TriangleBvh::kNone) {
            store(v, lim, st != kExterior);
            continue;
          }
          hint = hit.triangle;
          const bool inside = st == kOpen || (st == kSurface && surface_inside(p, hit));
          store(v, std::sqrt(hit.dist2), inside);
        }
        if (!progress.advance(1)) return;
      }
    });
    if (progress.cancelled()) return Status{Code::kCancelled, "cancelled during the exact distance pass"};
    clock.lap("exact distance");
  } else {
    // Seeds: surface voxels with their exact distance (and closest point, for the EDT).
    std::vector<uint64_t> seeds;
    for (size_t v = 0; v < n; ++v)
      if (state[v] == kSurface) seeds.push_back(v);
    std::vector<uint32_t> seed_tri(seeds.size());
    std::vector<uint8_t> seed_inside(seeds.size());
    std::vector<float> seed_d(seeds.size());
    progress.stage("surface distance", seeds.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, seeds.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
      uint32_t hint = TriangleBvh::kNone;
      for (size_t s = r.begin(); s != r.end(); ++s) {
        const uint64_t v = seeds[s];
        const Vec3 p = g.corner_local(v) + Vec3{0.5, 0.5, 0.5};
        const TriangleBvh::Hit hit = bvh.nearest(p, kInf, hint);
        hint = hit.triangle;
        seed_tri[s] = hit.triangle;
        seed_d[s] = float(std::sqrt(hit.dist2));
        seed_inside[s] = surface_inside(p, hit);
      }
      progress.advance(r.size());
    });
    clock.lap("surface distance");
    std::vector<float> dist;
    if (opt.method == VS_METHOD_EDT) {
      std::vector<uint32_t> seed_of(n, kNoSeed);
      for (size_t s = 0; s < seeds.size(); ++s) seed_of[seeds[s]] = uint32_t(s);
      std::vector<float> seed_d2;
      edt_nearest_seed(g, seed_of, &seed_d2);
      clock.lap("edt");
      dist.resize(n);
      // Exterior voxels whose nearest surface voxel centre is more than band_out + sqrt(3)/2 away are beyond the
      // band (the surface point lies within sqrt(3)/2 of that centre): no triangle distance needed.
      const double far2 = (band_out + 0.8661) * (band_out + 0.8661);
      tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 16), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t row = r.begin(); row != r.end(); ++row) {
          const uint32_t j = uint32_t(row % g.ny), k = uint32_t(row / g.ny);
          for (uint32_t i = 0; i < g.nx; ++i) {
            const size_t v = g.index(i, j, k);
            const uint32_t s = seed_of[v];
            if (s == kNoSeed || (state[v] == kExterior && seed_d2[v] > far2)) {
              dist[v] = float(kInf);
              continue;
            }
            // Distance to the nearest seed's closest triangle: a true distance to the surface, so never below
            // exact, and exact wherever the voxel shares that triangle with its nearest surface voxel.
            const Triangle& t = bvh.triangles()[seed_tri[s]];
            dist[v] = float(std::sqrt(closest_on_triangle(Vec3{i + 0.5, j + 0.5, k + 0.5}, t.a, t.b, t.c, t.degenerate).dist2));
          }
        }
      });
    } else {
      dist.assign(n, float(kInf));
      for (size_t s = 0; s < seeds.size(); ++s) dist[seeds[s]] = seed_d[s];
      chamfer_propagate(g, dist,
                        opt.method == VS_METHOD_CHAMFER ? ChamferMask::kChamfer345 : ChamferMask::kChamfer5x5x5);
      clock.lap("chamfer");
    }
    for (size_t s = 0; s < seeds.size(); ++s) dist[seeds[s]] = seed_d[s];
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 16), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t v = r.begin(); v != r.end(); ++v)
        if (state[v] != kSurface) store(v, dist[v], state[v] == kOpen);
    });
    for (size_t s = 0; s < seeds.size(); ++s) store(seeds[s], seed_d[s], seed_inside[s]);
    clock.lap("signs");
  }

  out.classes.resize(n);
  std::atomic<uint64_t> counts[3] = {0, 0, 0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 16), [&](const tbb::blocked_range<size_t>& r) {
    uint64_t local[3] = {0, 0, 0};
    for (size_t v = r.begin(); v != r.end(); ++v) {
      const uint8_t c = state[v] == kSurface ? VS_VOXEL_SURFACE
                                             : (state[v] == kExterior ? VS_VOXEL_EXTERIOR : VS_VOXEL_INTERIOR);
      out.classes[v] = c;
      ++local[c];
    }
    for (int c = 0; c < 3; ++c) counts[c].fetch_add(local[c], std::memory_order_relaxed);
  });
  for (int c = 0; c < 3; ++c) rep.counts[c] = counts[c].load();
  char params[512];
  std::snprintf(params, sizeof params,
                "{\"tool\":\"voxshell 0.1.0\",\"method\":\"%s\",\"voxel_size\":%.17g,\"resolution\":%d,"
                "\"band_in\":%.17g,\"band_out\":%.17g,\"sign\":\"%s\",\"union\":%s,\"triangles\":%zu}",
                method_name(opt.method), g.voxel_size, opt.resolution, band_in, band_out,
                opt.sign == SignMode::kFlood ? "flood" : "winding", use_union ? "true" : "false",
                mesh.triangles.size());
  out.build_params = params;
  progress.finish();
  clock.lap("classes");
  return out;
}

}  // namespace voxshell

#include "voxelizer/voxelize.h"

#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_group.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>

#include "runtime/src/simd_dispatch.h"
#include "voxelizer/chamfer_distance.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/euclidean_distance_transform.h"
#include "voxelizer/fast_winding_number.h"
#include "voxelizer/flood_fill.h"
#include "voxelizer/grid.h"
#include "voxelizer/grid_triangles.h"
#include "voxelizer/orient_faces.h"
#include "voxelizer/pseudonormal_sign.h"
#include "voxelizer/scan_convert.h"
#include "voxelizer/surface_voxel_distance.h"
#include "voxelizer/triangle_frame_batch.h"
#include "voxelizer/union_boundary.h"
#include "voxelizer/voxel_state.h"
#include "voxshell/version.h"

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

// Marks every voxel within Chebyshev distance r of a marked voxel (mask values 0 or 1): three separable 1D
// dilations, each an OR of 2r + 1 shifted copies of whole rows (x: bytes of a row; y: rows of a plane; z:
// planes), so that every access is sequential and the inner loops vectorise. r is the band width in voxels, a
// few. Byte loops over the grid take restrict pointers and a count by value: uint8_t stores may alias
// anything, and would otherwise force the compiler to reload bounds and give up on vectorising.
VOXSHELL_WIDE_CLONES
void mark_equal(const uint8_t* __restrict in, uint8_t* __restrict out, size_t n, uint8_t value) {
  for (size_t i = 0; i < n; ++i) out[i] = in[i] == value;
}

// Voxel classes from the fill states, in place (the state grid becomes the classes grid), and how many of
// each.
static_assert(kOpen == 0 && kSurface == 1 && kExterior == 2 && VS_VOXEL_EXTERIOR == 0 &&
                  VS_VOXEL_SURFACE == 1 && VS_VOXEL_INTERIOR == 2,
              "class = 2 - state");
VOXSHELL_WIDE_CLONES
void classify_in_place(uint8_t* __restrict state, size_t n, uint64_t counts[3]) {
  uint64_t surface = 0, exterior = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t s = state[i];
    state[i] = uint8_t(2 - s);
    surface += s == kSurface;
    exterior += s == kExterior;
  }
  counts[VS_VOXEL_SURFACE] = surface;
  counts[VS_VOXEL_EXTERIOR] = exterior;
  counts[VS_VOXEL_INTERIOR] = n - surface - exterior;
}

// Unsigned voxel distances to signed, clamped mesh units (what store() in voxelize() does to one voxel), for
// the voxels of a stretch that are not surface voxels.
VOXSHELL_WIDE_CLONES
void sign_stretch(float* __restrict v, const uint8_t* __restrict st, size_t n, double in_clamp,
                  double band_out, double h) {
  for (size_t i = 0; i < n; ++i) {
    const double d = v[i];
    const float in = float(std::min(d, in_clamp) * h), out = float(-std::min(d, band_out) * h);
    v[i] = st[i] == kSurface ? v[i] : st[i] == kOpen ? in : out;
  }
}

// The EDT's caps from the states: none inside (kEdtInf), far2 in the exterior band, and surface voxels need
// no seed.
VOXSHELL_WIDE_CLONES
void edt_caps(const uint8_t* __restrict st, size_t n, int64_t far2, int64_t* __restrict caps) {
  for (size_t i = 0; i < n; ++i) caps[i] = st[i] == kOpen ? kEdtInf : (st[i] == kExterior ? far2 : 0);
}

VOXSHELL_WIDE_CLONES
void or_into(uint8_t* __restrict out, const uint8_t* __restrict in, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] |= in[i];
}

void dilate_chebyshev(const GridSpec& g, GridVector<uint8_t>& mask, int r) {
  if (r <= 0) return;
  const ptrdiff_t nx = g.nx, ny = g.ny, nz = g.nz, plane = nx * ny;
  GridVector<uint8_t> tmp(mask.size());
  // out[q] = OR of in[q + d * step] over |d| <= r and 0 <= q/step + d < len, for `count` lines of `len`
  // elements.
  auto pass = [&](const uint8_t* in, uint8_t* out, ptrdiff_t lines, ptrdiff_t line_stride, ptrdiff_t len,
                  ptrdiff_t step, ptrdiff_t width) {
    tbb::parallel_for(
        tbb::blocked_range<ptrdiff_t>(0, lines, 1), [&](const tbb::blocked_range<ptrdiff_t>& br) {
          for (ptrdiff_t line = br.begin(); line != br.end(); ++line) {
            const uint8_t* src = in + line * line_stride;
            uint8_t* dst = out + line * line_stride;
            for (ptrdiff_t q = 0; q < len; ++q) {
              uint8_t* o = dst + q * step;
              std::memcpy(o, src + q * step, size_t(width));
              const ptrdiff_t lo = std::max<ptrdiff_t>(0, q - r), hi = std::min<ptrdiff_t>(len - 1, q + r);
              for (ptrdiff_t d = lo; d <= hi; ++d) or_into(o, src + d * step, size_t(width));
            }
          }
        });
  };
  // x: elements are bytes, one line per row.
  tbb::parallel_for(tbb::blocked_range<ptrdiff_t>(0, ny * nz, 64),
                    [&](const tbb::blocked_range<ptrdiff_t>& br) {
                      for (ptrdiff_t row = br.begin(); row != br.end(); ++row) {
                        const uint8_t* src = mask.data() + row * nx;
                        uint8_t* dst = tmp.data() + row * nx;
                        std::memcpy(dst, src, size_t(nx));
                        for (ptrdiff_t d = 1; d <= r; ++d) {
                          or_into(dst, src + d, size_t(nx - d));
                          or_into(dst + d, src, size_t(nx - d));
                        }
                      }
                    });
  pass(tmp.data(), mask.data(), nz, plane, ny, nx, nx);  // y: rows within each plane
  // z: planes, split into strips so that both cores share the work.
  const ptrdiff_t strip = 8192, strips = (plane + strip - 1) / strip;
  tbb::parallel_for(tbb::blocked_range<ptrdiff_t>(0, strips, 1),
                    [&](const tbb::blocked_range<ptrdiff_t>& br) {
                      for (ptrdiff_t s = br.begin(); s != br.end(); ++s) {
                        const ptrdiff_t lo = s * strip, w = std::min(strip, plane - lo);
                        for (ptrdiff_t k = 0; k < nz; ++k) {
                          uint8_t* o = tmp.data() + k * plane + lo;
                          std::memcpy(o, mask.data() + k * plane + lo, size_t(w));
                          for (ptrdiff_t d = std::max<ptrdiff_t>(0, k - r); d <= std::min(nz - 1, k + r); ++d)
                            or_into(o, mask.data() + d * plane + lo, size_t(w));
                        }
                      }
                    });
  mask.swap(tmp);
}

// The largest squared distance from an interior voxel to the nearest surface voxel of its own row (kEdtInf if
// a row holds interior voxels but no surface voxel): a bound on every interior voxel's distance to its
// nearest seed, which caps the EDT. spans: each row's voxels that may be interior. flood: the interior is
// what a flood fill from the grid's border did not reach, so the voxels between two neighbouring surface
// voxels of a row are all interior or all exterior (a run of them is face-connected), and none before a row's
// first surface voxel or after its last is interior: one state a gap then tells the gap's depth.
int64_t interior_row_bound2(const GridSpec& g, const VoxelStates& state, const std::vector<uint64_t>& seeds,
                            const std::vector<size_t>& row_start, const std::vector<RowSpan>& spans,
                            bool flood) {
  const size_t rows = size_t(g.ny) * g.nz;
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, rows, 64), int64_t(0),
      [&](const tbb::blocked_range<size_t>& r, int64_t best) {
        if (flood) {
          for (size_t row = r.begin(); row != r.end(); ++row)
            for (size_t s = row_start[row] + 1; s < row_start[row + 1]; ++s) {
              const int64_t gap = int64_t(seeds[s] - seeds[s - 1]);
              if (gap > 1 && state[seeds[s - 1] + 1] == kOpen) best = std::max(best, (gap / 2) * (gap / 2));
            }
          return best;
        }
        for (size_t row = r.begin(); row != r.end(); ++row) {
          const int lo = std::max(spans[row].lo, 0), hi = std::min(spans[row].hi, int(g.nx));
          if (lo >= hi) continue;
          const uint8_t* st = state.data() + row * g.nx;
          const size_t s0 = row_start[row], s1 = row_start[row + 1];
          if (s0 == s1) {
            if (count_equal(st + lo, size_t(hi - lo), kOpen)) return kEdtInf;
            continue;
          }
          auto x_of = [&](size_t s) { return int64_t(seeds[s] - row * g.nx); };
          size_t s = s0;  // the first seed at or after i
          for (int64_t i = lo; i < hi; ++i) {
            while (s < s1 && x_of(s) < i) ++s;
            if (st[i] != kOpen) continue;
            int64_t d = kEdtInf;
            if (s < s1) d = x_of(s) - i;
            if (s > s0) d = std::min(d, i - x_of(s - 1));
            best = std::max(best, d * d);
          }
        }
        return best;
      },
      [](int64_t a, int64_t b) { return std::max(a, b); });
}

// Up to eight distinct triangles found for the previous block: the next block's first guesses.
struct BlockHints {
  uint32_t tri[8];
  int count = 0;
  void add(uint32_t t) {
    for (int k = 0; k < count; ++k)
      if (tri[k] == t) return;
    if (count < 8) tri[count++] = t;
  }
};

// Calls fn(i0, j0, k0, hints) for every 4x2x2 block of voxels (the last ones cut by the grid) that meets the
// spans of its rows, in parallel over rows of blocks along x, each row in order so that hints carry from one
// block to the next.
template <class Fn>
void for_each_block(const GridSpec& g, const std::vector<RowSpan>& spans, Progress& progress, Fn&& fn) {
  const uint32_t by = (g.ny + 1) / 2, bz = (g.nz + 1) / 2;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(by) * bz, 2),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t row = r.begin(); row != r.end(); ++row) {
                        const uint32_t j0 = uint32_t(row % by) * 2, k0 = uint32_t(row / by) * 2;
                        int lo = int(g.nx), hi = 0;
                        for (uint32_t k = k0; k < std::min(k0 + 2, g.nz); ++k)
                          for (uint32_t j = j0; j < std::min(j0 + 2, g.ny); ++j) {
                            const RowSpan& sp = spans[j + size_t(k) * g.ny];
                            if (sp.lo < sp.hi) lo = std::min(lo, sp.lo), hi = std::max(hi, sp.hi);
                          }
                        BlockHints hints;
                        for (uint32_t i0 = uint32_t(lo) & ~3u; int(i0) < hi; i0 += 4) fn(i0, j0, k0, hints);
                        if (!progress.advance(1)) return;
                      }
                    });
}

}  // namespace

const char* method_name(vs_method m) {
  switch (m) {
    case VS_METHOD_EXACT:
      return "exact";
    case VS_METHOD_CHAMFER:
      return "chamfer";
    case VS_METHOD_CHAMFER5:
      return "chamfer5";
    case VS_METHOD_EDT:
      return "edt";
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
  // Grid-local geometry, double precision, alongside the (serial) check for overlapping parts.
  std::vector<Vec3> lv;
  std::vector<Triangle> tris;
  bool overlapping = false;
  tbb::parallel_invoke(
      [&] {
        overlapping =
            opt.union_mode == UnionMode::kAuto && has_overlapping_components(mesh.vertices, mesh.triangles);
      },
      [&] { tris = grid_triangles(g, mesh.vertices, mesh.triangles, &lv); });
  const bool use_union = opt.union_mode == UnionMode::kOn || overlapping;
  rep.union_used = use_union;
  rep.memory_estimate = estimate_memory(n, mesh.triangles.size(), opt.method, use_union);
  const uint64_t limit = opt.max_memory ? opt.max_memory : uint64_t(double(available_memory()) * 0.9);
  if (rep.memory_estimate > limit) {
    return Status{Code::kTooLarge, "the grid " + std::to_string(g.nx) + "x" + std::to_string(g.ny) + "x" +
                                       std::to_string(g.nz) + " (" + std::to_string(n) +
                                       " voxels) needs about " + gib(rep.memory_estimate) + " but only " +
                                       gib(limit) +
                                       " are available; use a larger --voxel-size or a smaller --resolution"};
  }
  const double band_in = opt.band_in;  // voxels, negative = unlimited
  const double band_out = opt.band_out;
  const double in_clamp = band_in < 0 ? kInf : band_in;

  // The trees that depend only on the mesh are built alongside scan conversion and the flood fill. They, and
  // everything else the side tasks touch, are declared before the task group so that they outlive the wait of
  // an early return.
  std::unique_ptr<FastWindingNumber> fwn;
  std::unique_ptr<TriangleBvh> bvh_ptr;
  std::unique_ptr<PseudonormalSign> pseudo;
  const float far_exterior = float(-band_out * g.voxel_size);
  GridVector<float> values_early;                 // see below
  FaceOrientation orientation;                    // see below
  std::vector<std::array<uint32_t, 3>> oriented;  // the triangles, reversed where orientation says
  // The winding number classifies in winding mode and in union mode, and checks the flood fill for leaks. A
  // surface without boundary (every edge shared by an even number of faces) cannot leak: a face-adjacent step
  // between voxel centres that crosses it crosses it inside one of the two closed voxel boxes, which scan
  // conversion has therefore marked as surface. So on a closed mesh in flood mode, neither the tree nor the
  // check is needed.
  // Both sign tests assume one orientation: faces that disagree with their neighbours are taken reversed
  // (orient_faces()), in the winding number's copy of the triangles and in the pseudonormals.
  EdgeRuns edges;  // shared by the orientation and the pseudonormals
  const auto orient = [&] {
    edges = edge_runs(lv.size(), mesh.triangles);
    orientation = orient_faces(lv, mesh.triangles, &edges);
    if (!orientation.flips) return;
    oriented = mesh.triangles;
    for (size_t t = 0; t < oriented.size(); ++t)
      if (orientation.flipped[t]) std::swap(oriented[t][1], oriented[t][2]);
  };
  const auto build_fwn = [&] {
    fwn = std::make_unique<FastWindingNumber>(lv, orientation.flips ? oriented : mesh.triangles);
  };
  // Two groups: what the surface voxels' signs need (sign_side), which the chamfer and EDT seeds wait for
  // before their distances, and the rest (side).
  tbb::task_group side, sign_side;
  struct WaitOnExit {
    tbb::task_group& a;
    tbb::task_group& b;
    ~WaitOnExit() {
      quietly(a);
      quietly(b);
    }
    static void quietly(tbb::task_group& g) {
      try {
        g.wait();
      } catch (...) {
      }
    }
  } wait_on_exit{side, sign_side};
  if (use_union || opt.sign != SignMode::kFlood)
    sign_side.run([&] {
      orient();
      build_fwn();
    });
  if (!use_union) {
    // chamfer and edt seed only the surface voxels, which surface_voxel_distance() finds without a tree.
    if (opt.method == VS_METHOD_EXACT) side.run([&] { bvh_ptr = std::make_unique<TriangleBvh>(tris); });
    if (opt.sign == SignMode::kFlood)
      sign_side.run([&] {
        orient();
        pseudo = std::make_unique<PseudonormalSign>(lv, mesh.triangles, &orientation.flipped, &edges);
        if (!pseudo->closed()) build_fwn();
      });
  }

  // The distance grid, filled with the far exterior value on the side: its first touch (page faults, the
  // largest cost of a fill) then overlaps the serial parts of the stages below. Exact keeps the value outside
  // the band; chamfer outside its reach; the EDT writes over it.
  side.run([&] {
    values_early.resize(n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 16), [&](const tbb::blocked_range<size_t>& r) {
      std::fill(values_early.begin() + ptrdiff_t(r.begin()), values_early.begin() + ptrdiff_t(r.end()),
                far_exterior);
    });
  });

  VoxelStates state(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 16), [&](const tbb::blocked_range<size_t>& r) {
    std::memset(state.data() + r.begin(), kOpen, r.size());
  });
  std::vector<SurfaceHit> hits;
  if (Status s = scan_convert(g, tris, state, use_union ? &hits : nullptr, progress); !s.ok()) return s;
  clock.lap("scan conversion");

  // Each row's voxels that are not exterior, from the flood fill (empty: not known, winding mode).
  std::vector<RowSpan> solid;
  const std::vector<RowSpan>* solid_rows = nullptr;
  if (opt.sign == SignMode::kFlood) {
    flood_fill_exterior(g, state, &solid);
    solid_rows = &solid;
    clock.lap("flood fill");
  }
  // Surface voxels: which side of the surface their centre is on, from their nearest point on `on` (the
  // triangles the hit indexes).
  std::unique_ptr<PartWinding> parts;
  auto surface_inside = [&](Vec3 p, const TriangleBvh::Hit& hit, const std::vector<Triangle>& on) {
    if (hit.dist2 == 0) return true;
    if (pseudo) return pseudo->inside(p, hit.point, on[hit.triangle].source, hit.feature);
    if (parts) return parts->inside_any(p);
    return (*fwn)(p) >= 0.5;
  };
  // Chamfer and EDT seeds: surface voxels with their exact distance, nearest triangle and side. Outside union
  // mode they need no tree, so they are found while the trees are still being built; each seed's side is
  // taken as soon as its distance is final.
  const size_t rows = size_t(g.ny) * g.nz;
  std::vector<size_t> row_start;
  std::vector<uint64_t> seeds;
  std::vector<uint32_t> seed_tri;
  std::vector<uint8_t> seed_inside;
  std::vector<float> seed_d;
  auto find_seeds_with = [&](const std::vector<Triangle>& on, const TriangleBvh* tree) {
    surface_seeds(g, state, seeds, row_start, solid_rows);
    seed_tri.resize(seeds.size());
    seed_inside.resize(seeds.size());
    seed_d.resize(seeds.size());
    progress.stage("surface distance", (g.nz + 3) / 4);
    surface_voxel_distance(
        g, on, tree, seeds, row_start, progress, [&](size_t s, const TriangleBvh::Hit& hit) {
          seed_tri[s] = hit.triangle;
          seed_d[s] = float(std::sqrt(hit.dist2));
          seed_inside[s] = surface_inside(g.corner_local(seeds[s]) + Vec3{0.5, 0.5, 0.5}, hit, on);
        });
  };
  if (opt.method != VS_METHOD_EXACT && !use_union) {
    sign_side.wait();
    clock.lap("signs' structures (built alongside)");
    find_seeds_with(tris, nullptr);
    if (progress.cancelled()) return Status{Code::kCancelled, "cancelled during the surface distance pass"};
    clock.lap("surface distance");
  }
  sign_side.wait();
  side.wait();
  clock.lap("trees (built alongside)");
  rep.reoriented_faces = orientation.flips;
  if (orientation.flips) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%zu of %zu faces are oriented against their neighbours; the signs take them reversed",
                  orientation.flips, mesh.triangles.size());
    rep.warnings.push_back(buf);
  }

  if (use_union) {
    const std::vector<uint32_t> component = triangle_components(mesh.vertices.size(), mesh.triangles);
    parts = std::make_unique<PartWinding>(lv, mesh.triangles, component);
    auto ub = union_boundary(g, tris, hits, component, *parts, progress);
    if (!ub.ok()) return ub.status();
    hits.clear();
    hits.shrink_to_fit();
    for (uint64_t v : ub->buried_voxels) state[v] = kOpen;  // buried: interior of the union
    rep.buried_surface_voxels = ub->buried_voxels.size();
    rep.contested_triangles = ub->contested_triangles;
    rep.union_fragments = ub->fragments;
    clock.lap("union boundary");
    if (ub->primitives.empty())
      return Status{Code::kInvalidInput, "every face of the mesh is buried inside another part"};
    bvh_ptr = std::make_unique<TriangleBvh>(std::move(ub->primitives));
    clock.lap("bvh");
    // When no face crosses another part, every face is wholly kept or wholly buried, and the kept ones are a
    // surface without self-intersections: if it is closed and no two parts share a vertex (whose pseudonormal
    // would mix them), a surface voxel's side is the pseudonormal test at its nearest kept point (Baerentzen
    // and Aanaes 2005), the same answer as the parts' winding numbers at a fraction of the cost.
    if (ub->contested_triangles == 0) {
      std::vector<uint32_t> vertex_part(lv.size(), UINT32_MAX);
      bool shared = false;
      for (size_t t = 0; t < mesh.triangles.size() && !shared; ++t)
        for (uint32_t v : mesh.triangles[t]) {
          if (vertex_part[v] == UINT32_MAX) vertex_part[v] = component[t];
          shared |= vertex_part[v] != component[t];
        }
      if (!shared) {
        pseudo = std::make_unique<PseudonormalSign>(lv, mesh.triangles, &orientation.flipped, &edges);
        if (!pseudo->closed()) pseudo.reset();
      }
      rep.union_pseudonormal_signs = pseudo != nullptr;
      clock.lap("pseudonormals");
    }
  }
  if (bvh_ptr) tris = {};
  // The triangles distances are measured to: the tree's when there is one (the union's boundary in union
  // mode).
  const std::vector<Triangle>& prims = bvh_ptr ? bvh_ptr->triangles() : tris;
  const FastWindingNumber* winding = fwn.get();

  if (opt.sign == SignMode::kFlood && !winding) {
    rep.leak_check_skipped = true;  // a closed surface: see above
  } else if (opt.sign == SignMode::kFlood) {
    // Leak check: the flood fill leaks through holes; compare it with the winding number on a sample.
    const size_t stride = std::max<size_t>(1, n / 4000);
    std::vector<size_t> sample;
    for (size_t v = stride / 2; v < n; v += stride)
      if (state[v] != kSurface) sample.push_back(v);
    std::atomic<uint64_t> mismatches{0};
    const FastWindingNumber& w = *winding;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, sample.size(), 64),
                      [&](const tbb::blocked_range<size_t>& r) {
                        for (size_t s = r.begin(); s != r.end(); ++s) {
                          const size_t v = sample[s];
                          const Vec3 p = g.corner_local(v) + Vec3{0.5, 0.5, 0.5};
                          const double wn = w(p);
                          const bool flood_inside = state[v] == kOpen;
                          // Margins of 0.1 around 1/2 absorb the fast winding number's far-field error;
                          // across large holes the interior of a shape has w of only 0.7 to 0.9.
                          if ((flood_inside && wn < 0.4) || (!flood_inside && wn > 0.6))
                            mismatches.fetch_add(1);
                        }
                      });
    rep.leak_samples = sample.size();
    rep.leak_mismatches = mismatches.load();
    if (rep.leak_mismatches > std::max<uint64_t>(2, rep.leak_samples / 500)) {
      char buf[256];
      std::snprintf(
          buf, sizeof buf,
          "the exterior flood fill disagrees with the winding number on %.1f%% of %llu sampled voxels: "
          "the surface has holes or is not closed; rerun with --sign winding",
          100.0 * double(rep.leak_mismatches) / double(rep.leak_samples),
          (unsigned long long)rep.leak_samples);
      rep.warnings.push_back(buf);
    }
    clock.lap("leak check");
  } else {
    const FastWindingNumber& w = *winding;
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
  out.values.swap(values_early);  // filled (side.wait() above)
  GridVector<float>& values = out.values;
  // Chamfer: the region that needs values, every row's stretch within Chebyshev distance band_out + 2 of the
  // solid. A chamfer value within the exterior band comes from a path that stays within band_out of its
  // seed, so the band is as if the whole grid were swept; the rest of the exterior is clamped to -band_out
  // anyway. The propagation reads up to two voxels beyond a row's span, in the rows up to two away: `reach`
  // is that neighbourhood. Values start unknown (infinite) in the reach and at the far exterior value
  // elsewhere, so that each voxel outside the reach is written once. The EDT's spans are narrower: it reads
  // no neighbours, and an exterior voxel whose nearest surface voxel centre is more than band_out + sqrt(3)/2
  // away is beyond the band (the surface point lies within sqrt(3)/2 of that centre), so only voxels within
  // Chebyshev distance sqrt(far2) of the solid need a value.
  const double far2 = (band_out + 0.8661) * (band_out + 0.8661);
  const int64_t far2_int = int64_t(std::floor(far2));  // squared voxel distances are integers
  int edt_reach = 0;
  while (int64_t(edt_reach + 1) * (edt_reach + 1) <= far2_int) ++edt_reach;
  std::atomic<uint64_t> counts[3] = {0, 0, 0};  // voxel classes
  std::vector<RowSpan> spans, reach;
  if (opt.method != VS_METHOD_EXACT) {
    spans = solid_row_spans(g, state, opt.method == VS_METHOD_EDT ? edt_reach : int(std::ceil(band_out)) + 2,
                            solid_rows);
    constexpr int kReadReach = 2;       // the 5x5x5 mask's reach
    if (opt.method != VS_METHOD_EDT) {  // the transform writes every voxel it needs
      reach = grow_row_spans(g, spans, kReadReach);
      tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 64), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t row = r.begin(); row != r.end(); ++row) {
          float* v = values.data() + row * g.nx;
          std::fill(v + reach[row].lo, v + reach[row].hi, HUGE_VALF);
        }
      });
    }
  }
  const double h = g.voxel_size;
  auto store = [&](size_t v, double d_voxels, bool inside) {
    values[v] = float(inside ? std::min(d_voxels, in_clamp) * h : -std::min(d_voxels, band_out) * h);
  };
  // What sign_stretch() makes of an unsigned voxel distance d (a float) for a voxel that is not surface.
  auto signed_value = [&](float d, uint8_t st) {
    const double dd = d;
    return float(st == kOpen ? std::min(dd, in_clamp) * h : -std::min(dd, band_out) * h);
  };
  const size_t block_rows = size_t((g.ny + 1) / 2) * ((g.nz + 1) / 2);
  // Chamfer and EDT: a row's voxel classes in place, counted into local. Outside its span a row is exterior
  // (the span holds every voxel within reach of one that is not).
  auto classify_row = [&](size_t row, uint64_t local[3]) {
    uint8_t* st = state.data() + row * g.nx;
    const int s0 = std::min(spans[row].lo, int(g.nx)), s1 = std::max(spans[row].hi, s0);
    uint64_t c[3];
    classify_in_place(st + s0, size_t(s1 - s0), c);
    std::memset(st, VS_VOXEL_EXTERIOR, size_t(s0));
    std::memset(st + s1, VS_VOXEL_EXTERIOR, g.nx - size_t(s1));
    c[VS_VOXEL_EXTERIOR] += g.nx - size_t(s1 - s0);
    for (int q = 0; q < 3; ++q) local[q] += c[q];
  };

  if (opt.method == VS_METHOD_EXACT) {
    GridVector<uint8_t> band(n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 16), [&](const tbb::blocked_range<size_t>& r) {
      mark_equal(state.data() + r.begin(), band.data() + r.begin(), r.size(), kSurface);
    });
    // A voxel centre within band_out of the surface has its closest surface point in some surface voxel,
    // whose centre is within band_out + 1/2 in every coordinate: index offsets of at most floor(band_out +
    // 1/2).
    dilate_chebyshev(g, band, int(std::floor(band_out + 0.5)));
    // Every voxel the blocks must see (surface, interior, band) is within the band's reach of a solid voxel.
    spans = solid_row_spans(g, state, int(std::floor(band_out + 0.5)) + 1, solid_rows);
    clock.lap("exterior band");
    progress.stage("exact distance", block_rows);
    for_each_block(g, spans, progress, [&](uint32_t i0, uint32_t j0, uint32_t k0, BlockHints& hints) {
      // Lanes 0-7 and 8-15 are 2x2x2 cubes side by side: the halves that a CPU without AVX-512 traverses
      // apart.
      Vec3 p[16];
      double lim2[16];
      size_t idx[16];
      uint32_t active = 0;
      for (int l = 0; l < 16; ++l) {
        const uint32_t i = i0 + (l & 1) + 2 * (l >> 3), j = j0 + (l >> 1 & 1), k = k0 + (l >> 2 & 1);
        if (i >= g.nx || j >= g.ny || k >= g.nz) continue;
        const size_t v = g.index(i, j, k);
        const uint8_t st = state[v];
        if (st == kExterior && !band[v]) continue;
        const double lim = st == kSurface ? kInf : (st == kExterior ? band_out : in_clamp);
        p[l] = Vec3{i + 0.5, j + 0.5, k + 0.5};
        lim2[l] = lim == kInf ? kInf : lim * lim;
        idx[l] = v;
        active |= 1u << l;
      }
      if (!active) return;
      TriangleBvh::Hit res[16];
      bvh_ptr->nearest_block(p, active, lim2, hints.tri, hints.count, res);
      hints.count = 0;
      for (int l = 0; l < 16; ++l) {
        if (!(active >> l & 1)) continue;
        const size_t v = idx[l];
        const uint8_t st = state[v];
        if (res[l].triangle == TriangleBvh::kNone) {
          store(v, std::sqrt(lim2[l]), st != kExterior);
          continue;
        }
        hints.add(res[l].triangle);
        const bool inside = st == kOpen || (st == kSurface && surface_inside(p[l], res[l], prims));
        store(v, std::sqrt(res[l].dist2), inside);
      }
    });
    if (progress.cancelled()) return Status{Code::kCancelled, "cancelled during the exact distance pass"};
    clock.lap("exact distance");
  } else {
    if (row_start.empty()) {
      find_seeds_with(prims, bvh_ptr.get());
      clock.lap("surface distance");
    }
    if (progress.cancelled()) return Status{Code::kCancelled, "cancelled during the surface distance pass"};
    const size_t seed_count = seeds.size();
    // Seeds are distinct voxels, so their values are written in parallel too.
    auto for_each_seed = [&](auto&& fn) {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, seed_count, 1024),
                        [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t s = r.begin(); s != r.end(); ++s) fn(s);
                        });
    };
    if (opt.method == VS_METHOD_EDT) {
      // The transform runs in the distance grid's own words, then each finished row becomes distances.
      // Exterior voxels farther than far2 from their nearest surface voxel need no triangle distance (above).
      if (seed_count >= 0xFFFFFFFEu)
        return Status{Code::kTooLarge, "the grid has " + std::to_string(seed_count) +
                                           " surface voxels; --method edt handles fewer than 2^32 - 2: "
                                           "use --method chamfer5 or a larger --voxel-size"};
      float* vals = values.data();
      // The cap: interior voxels need their nearest seed whatever its distance, exterior ones only within
      // far2.
      const int64_t cap2 = std::max(
          far2_int,
          interior_row_bound2(g, state, seeds, row_start, spans, opt.sign == SignMode::kFlood && !use_union));
      // The seeds' triangles prepared once each, numbered in the order the seeds (in grid order) first meet
      // them, so that the voxels of nearby rows find their frames near each other in memory. Only the last
      // pass needs them: they are made (the numbering serially) alongside the first two.
      constexpr uint32_t kNoFrame = 0xFFFFFFFFu;
      std::vector<uint32_t> seed_frame(seed_count), frame_of(prims.size(), kNoFrame), frame_tri;
      std::unique_ptr<TriangleFrame[]> frames;
      tbb::task_group framing;
      framing.run([&] {
        for (size_t s = 0; s < seed_count; ++s) {
          uint32_t& f = frame_of[seed_tri[s]];
          if (f == kNoFrame) f = uint32_t(frame_tri.size()), frame_tri.push_back(seed_tri[s]);
          seed_frame[s] = f;
        }
        // Uninitialised, so that the threads that fill the frames are the first to touch their pages.
        frames.reset(new TriangleFrame[frame_tri.size()]);
        const tbb::blocked_range<size_t> frame_range(0, frame_tri.size(), 1024);
        tbb::parallel_for(frame_range, [&](const tbb::blocked_range<size_t>& r) {
          for (size_t f = r.begin(); f != r.end(); ++f) {
            const Triangle& t = prims[frame_tri[f]];
            frames[f] = triangle_frame(t.a, t.b, t.c, t.degenerate);
          }
        });
      });
      struct WaitForFraming {
        tbb::task_group& g;
        ~WaitForFraming() { WaitOnExit::quietly(g); }
      } wait_for_framing{framing};
      // The transform's region: in flood mode the spans, which hold the solid and the band (see
      // edt_nearest_seed()); the words outside keep the far exterior value. A winding-number solid can meet
      // the exterior without a surface voxel between them (at a hole), so there it runs over the whole grid.
      const std::vector<RowSpan>* region = opt.sign == SignMode::kFlood ? &spans : nullptr;
      EdtLastPass last;
      last.ready = [&] { framing.wait(); };
      // The voxels of a row the transform hands over that need a value: those in the spans (the same in flood
      // mode; in winding mode the transform runs over whole rows).
      auto needed = [&](const EdtRow& r) {
        const size_t row = r.j + size_t(r.k) * g.ny;
        const int lo = std::max(spans[row].lo, int(r.lo)),
                  hi = std::max(std::min(spans[row].hi, int(r.hi)), lo);
        return std::pair<uint32_t, uint32_t>(uint32_t(lo), uint32_t(hi));
      };
      // Each voxel's cap (edt_caps()); none for the voxels outside the spans.
      last.caps = [&](const EdtRow& r, int64_t* caps) {
        const uint8_t* st = state.data() + (r.j + size_t(r.k) * g.ny) * g.nx;
        const auto [lo, hi] = needed(r);
        std::fill(caps, caps + (lo - r.lo), int64_t(0));
        std::fill(caps + (hi - r.lo), caps + (r.hi - r.lo), int64_t(0));
        edt_caps(st + lo, hi - lo, far2_int, caps + (lo - r.lo));
      };
      // The rows' classes are taken as each row is finished (while its states are in cache), counted per
      // thread.
      tbb::combinable<std::array<uint64_t, 3>> class_counts([] { return std::array<uint64_t, 3>{0, 0, 0}; });
      last.finish = [&](const EdtRow& r, const uint32_t* nearest, const int64_t* dist2) {
        const size_t row = r.j + size_t(r.k) * g.ny;
        const uint8_t* st = state.data() + row * g.nx;
        float* row_vals = vals + row * g.nx;
        const auto [lo, hi] = needed(r);
        if (!region) {  // else the transform left the words outside the spans as they were
          std::fill(row_vals, row_vals + lo, far_exterior);
          std::fill(row_vals + hi, row_vals + g.nx, far_exterior);
        }
        // Distances to triangles a batch at a time: the triangles are fetched ahead of the arithmetic, and
        // the square roots are taken together. Each value goes in signed and clamped (signed_value()), in
        // mesh units.
        constexpr uint32_t kBatch = 64;
        uint32_t at[kBatch];
        const TriangleFrame* tri[kBatch];
        double d2[kBatch];
        uint32_t m = 0;
        auto flush = [&] {
          frame_dist2_batch(tri, at, r.j + 0.5, r.k + 0.5, m, d2);
          for (uint32_t c = 0; c < m; ++c) row_vals[at[c]] = signed_value(float(std::sqrt(d2[c])), st[at[c]]);
          m = 0;
        };
        for (uint32_t i = lo; i < hi; ++i) {
          const uint32_t s = nearest[i - r.lo];
          if (st[i] == kSurface) {
            row_vals[i] = 0;  // its seed's value, stored below
          } else if (s == kNoSeed || (st[i] == kExterior && dist2[i - r.lo] > far2_int)) {
            row_vals[i] = signed_value(HUGE_VALF, st[i]);
          } else {
            // Distance to the nearest seed's closest triangle: a true distance to the surface, so never below
            // exact, and exact wherever the voxel shares that triangle with its nearest surface voxel.
            at[m] = i;
            tri[m] = &frames[seed_frame[s]];
            __builtin_prefetch(tri[m]);
            __builtin_prefetch(reinterpret_cast<const char*>(tri[m]) + 64);
            if (++m == kBatch) flush();
          }
        }
        flush();
        classify_row(row, class_counts.local().data());
      };
      edt_nearest_seed(g, seeds, row_start, cap2, reinterpret_cast<AliasU32*>(vals), last, region);
      // The rows the transform did not hand over (flood mode, no voxel in the span): exterior, and already
      // the far exterior value.
      if (region)
        tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 256), [&](const tbb::blocked_range<size_t>& r) {
          uint64_t* local = class_counts.local().data();
          for (size_t row = r.begin(); row != r.end(); ++row)
            if (spans[row].lo >= spans[row].hi) classify_row(row, local);
        });
      class_counts.combine_each([&](const std::array<uint64_t, 3>& c) {
        for (int q = 0; q < 3; ++q) counts[q].fetch_add(c[q], std::memory_order_relaxed);
      });
      clock.lap("edt");
    } else {
      for_each_seed([&](size_t s) { values[seeds[s]] = seed_d[s]; });
      chamfer_propagate(
          g, values.data(),
          opt.method == VS_METHOD_CHAMFER ? ChamferMask::kChamfer345 : ChamferMask::kChamfer5x5x5, &spans);
      clock.lap("chamfer");
      // Unsigned voxel distances to signed, clamped mesh units; in the reach beyond the spans, the far
      // exterior value. The voxel classes, row by row alongside.
      tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 16), [&](const tbb::blocked_range<size_t>& r) {
        uint64_t local[3] = {0, 0, 0};
        for (size_t row = r.begin(); row != r.end(); ++row) {
          const size_t base = row * g.nx;
          const int lo = std::max(spans[row].lo, reach[row].lo),
                    hi = std::max(std::min(spans[row].hi, reach[row].hi), lo);
          float* v = values.data() + base;
          std::fill(v + reach[row].lo, v + lo, far_exterior);
          sign_stretch(v + lo, state.data() + base + size_t(lo), size_t(hi - lo), in_clamp, band_out, h);
          std::fill(v + hi, v + std::max(hi, reach[row].hi), far_exterior);
          classify_row(row, local);
        }
        for (int q = 0; q < 3; ++q) counts[q].fetch_add(local[q], std::memory_order_relaxed);
      });
    }
    for_each_seed([&](size_t s) { store(seeds[s], seed_d[s], seed_inside[s]); });
    clock.lap("signs");
  }

  if (opt.method == VS_METHOD_EXACT) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 16), [&](const tbb::blocked_range<size_t>& r) {
      uint64_t local[3];
      classify_in_place(state.data() + r.begin(), r.size(), local);
      for (int c = 0; c < 3; ++c) counts[c].fetch_add(local[c], std::memory_order_relaxed);
    });
  }
  out.classes = std::move(state);  // classes now
  for (int c = 0; c < 3; ++c) rep.counts[c] = counts[c].load();
  char params[512];
  std::snprintf(params, sizeof params,
                "{\"tool\":\"voxshell " VS_VERSION_STRING
                "\",\"method\":\"%s\",\"voxel_size\":%.17g,\"resolution\":%d,"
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

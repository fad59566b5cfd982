// voxshell bench accuracy MESH... [--resolutions ...] [--methods ...] [--samples N] [--repeats R]
// [--sign flood|winding] [--json|--csv]: for each mesh, resolution and method, the build time (median of R
// runs), the peak memory of a run, and the error of the stored distances against the exact signed distance to
// the triangles, computed here in double (a BVH in grid-local coordinates, the sign from the generalized
// winding number):
//   - at N random voxel centres of the stored region (the interior and the exterior band): maximum, RMS and
//   p99,
//     in voxels and in mesh units, the fraction on the wrong side, and the error against depth in bins;
//   - at N random points of that region (uniform in its voxels), looked up as the runtime does (nearest
//   voxel,
//     and trilinear).
// OpenVDB's meshToSignedDistanceField on the same mesh and grid is a row of the same table, timed in the same
// run.
// An assembly of overlapping parts is measured to the boundary of their union (see Reference below); samples
// whose reference is unresolved are left out and counted (unresolved_fraction). With closed parts the
// envelopes widen by 0.02 voxel (the contact tolerance, voxelizer/union_boundary.h); with open parts none is
// stated. A void that the parts enclose (or seal off through gaps thinner than a voxel) is outside every part
// but unreachable by the flood fill, so the voxmap holds it interior, as VPS does: such samples (voxmap
// inside, reference outside) are counted (sealed_fraction) and measured by their distance to the void's wall.
// --check holds each method to the envelope it states, at every sampled centre (d the exact depth in voxels):
//   exact within 1e-4 voxel; edt within sqrt(3) voxels (never below exact by more than rounding);
//   chamfer within sqrt(3) + 0.106 (|d| + sqrt(3)/2) voxels, chamfer5 within sqrt(3) + 0.049 (|d| +
//   sqrt(3)/2): the path from the surface voxel holding the closest point is at most sqrt(3)/2 longer than d,
//   its seed at most sqrt(3)/2 from the surface (together sqrt(3)), and the mask overstates that path by its
//   relative error; none of them on the wrong side.
#include "cli/bench_accuracy.h"

#include <malloc.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <sstream>

#include "cli/common.h"
#include "formats/mesh.h"
#include "formats/voxmap_file.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/edge_runs.h"
#include "voxelizer/fast_winding_number.h"
#include "voxelizer/grid.h"
#include "voxelizer/openvdb_reference.h"
#include "voxelizer/union_boundary.h"
#include "voxelizer/voxelize.h"
#include "voxshell/voxmap.h"

namespace voxshell::cli {
namespace {

// Peak resident memory of what runs between reset_peak() and peak_bytes(), over the resident size before it
// (Linux: clear_refs 5 resets VmHWM). 0 where the kernel does not say.
uint64_t status_kib(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::stoull(line.substr(std::strlen(key)));
  return 0;
}
uint64_t reset_peak() {
  malloc_trim(0);  // hand freed memory back, so that the next run's allocations show in the resident size
  std::ofstream("/proc/self/clear_refs") << "5";
  return status_kib("VmRSS:");
}
uint64_t peak_bytes(uint64_t base_kib) {
  const uint64_t hwm = status_kib("VmHWM:");
  return hwm > base_kib ? (hwm - base_kib) * 1024 : 0;
}

struct Stats {
  double max = 0, rms = 0, p99 = 0;
};
Stats stats_of(std::vector<double>& e) {
  Stats s;
  if (e.empty()) return s;
  double sum2 = 0;
  for (double x : e) s.max = std::max(s.max, x), sum2 += x * x;
  s.rms = std::sqrt(sum2 / double(e.size()));
  const size_t k = std::min(e.size() - 1, size_t(std::ceil(0.99 * double(e.size()))) - 1);
  std::nth_element(e.begin(), e.begin() + ptrdiff_t(k), e.end());
  s.p99 = e[k];
  return s;
}

// The exact signed distance in mesh units at grid-local points (voxel units).
// An assembly of overlapping parts is measured to the boundary of their union: outside the union that is the
// distance to the nearest triangle (the nearest point of the union lies on some part's surface, outside the
// others); inside, the nearest triangle point q is the answer when it lies on the union's boundary (inside no
// other part), since every boundary point lies on some triangle. When q is buried inside another part the
// true depth is larger and not known here: such a sample is "unresolved" and left out (the rows count them).
enum class Assembly { kNone, kClosedParts, kOpenParts };

struct Reference {
  std::vector<Vec3> verts;
  TriangleBvh bvh;
  FastWindingNumber winding;
  Assembly kind_ = Assembly::kNone;
  double h;
  Reference(const TriangleMesh& mesh, const GridSpec& g)
      : verts(local_vertices(mesh, g)),
        bvh(local_triangles(mesh, verts)),
        winding(verts, mesh.triangles),
        h(g.voxel_size) {
    if (has_overlapping_components(verts, mesh.triangles))
      kind_ = edge_runs(verts.size(), mesh.triangles).closed_mod2() ? Assembly::kClosedParts
                                                                    : Assembly::kOpenParts;
  }
  Assembly kind() const { return kind_; }
  static std::vector<Vec3> local_vertices(const TriangleMesh& mesh, const GridSpec& g) {
    std::vector<Vec3> v(mesh.vertices.size());
    for (size_t i = 0; i < v.size(); ++i) v[i] = g.to_local(mesh.vertices[i]);
    return v;
  }
  static std::vector<Triangle> local_triangles(const TriangleMesh& mesh, const std::vector<Vec3>& v) {
    std::vector<Triangle> t(mesh.triangles.size());
    for (size_t i = 0; i < t.size(); ++i) {
      const auto& f = mesh.triangles[i];
      t[i] = {v[f[0]], v[f[1]], v[f[2]], uint32_t(i), is_degenerate(v[f[0]], v[f[1]], v[f[2]])};
    }
    return t;
  }
  bool assembly() const { return kind_ != Assembly::kNone; }
  // The signed distance at `local`, false where it is unresolved (see above).
  bool operator()(Vec3 local, double* out) const {
    const TriangleBvh::Hit hit = bvh.nearest(local, HUGE_VAL);
    const double d = std::sqrt(hit.dist2) * h;
    if (!assembly()) {
      *out = winding(local) >= 0.5 ? d : -d;
      return true;
    }
    // Inside some part: the whole mesh's winding number is the number of parts that hold the point (closed,
    // outward parts), so one evaluation decides what one a part would.
    if (winding(local) < 0.5) {
      *out = -d;
      return true;
    }
    *out = d;
    if (hit.triangle == TriangleBvh::kNone || !(hit.dist2 > 0)) return false;
    // The open ball about `local` through q holds no surface, so it lies inside the union; q is on the
    // union's boundary when the point just beyond q along the ray from `local` is outside every part. (A face
    // that touches another part's face is buried: the ray goes on into that part. The winding number on such
    // a face itself is 1/2 and would decide nothing.)
    const Vec3 dir = (hit.point - local) / std::sqrt(hit.dist2);
    return winding(hit.point + dir * 1e-3) < 0.5;
  }
};

struct Row {
  std::string mesh, method;
  int resolution;
  uint32_t dims[3];
  double seconds = 0;
  uint64_t peak = 0;
  double h;
  Stats centre, nearest, trilinear;
  double wrong_side;
  double unresolved = 0;  // assemblies: the share of samples whose reference is unresolved (left out)
  double sealed = 0;  // assemblies: the share of samples in sealed voids (outside every part, held interior)
  nlohmann::json by_depth;
  size_t violations = 0;
  std::string first_violation;
};

// The envelope of a method at exact depth d (voxels); negative: none is stated (OpenVDB).
// An assembly of closed parts is exact to its union's boundary but for faces within the contact tolerance of
// another part (voxelizer/union_boundary.h): 0.02 voxel more. Open parts have no inside and the union of
// such an assembly has no stated bound.
double envelope(const std::string& m, double d, Assembly assembly = Assembly::kNone) {
  if (assembly == Assembly::kOpenParts) return -1;
  if (assembly == Assembly::kClosedParts && m != "openvdb") return envelope(m, d) + 0.02;
  if (m == "exact") return 1e-4;
  if (m == "edt") return std::sqrt(3.0) + 1e-4;
  const double half_diagonal = std::sqrt(3.0) / 2;
  if (m == "chamfer") return std::sqrt(3.0) + 0.106 * (std::fabs(d) + half_diagonal);
  if (m == "chamfer5") return std::sqrt(3.0) + 0.049 * (std::fabs(d) + half_diagonal);
  return -1;
}

}  // namespace

int run_bench_accuracy(const AccuracyArgs& a) {
  for (const std::string& m : a.methods) {
    vs_method vm;
    if (m != "openvdb" && !parse_method(m, &vm))
      return fail("bench accuracy: unknown method \"" + m + "\" (exact, edt, chamfer, chamfer5, openvdb)", 2);
  }
  std::vector<Row> rows;
  for (const std::string& path : a.meshes) {
    auto mesh = load_mesh(path);
    if (!mesh.ok()) return fail(mesh.status());
    const std::string name = path.substr(path.find_last_of('/') + 1);
    for (int res : a.resolutions) {
      VoxelizeOptions opt;
      opt.resolution = res;
      opt.band_out = a.band_out;
      opt.sign = a.winding ? SignMode::kWinding : SignMode::kFlood;
      // The grid every method shares, and the exact reference on it.
      opt.method = VS_METHOD_EXACT;
      auto probe = voxelize(mesh.value(), opt);
      if (!probe.ok()) return fail(path + ": " + probe.status().message());
      const VoxmapData& ex = probe.value();
      GridSpec g;
      g.nx = ex.dims[0], g.ny = ex.dims[1], g.nz = ex.dims[2];
      g.origin = ex.origin;
      g.voxel_size = ex.voxel_size;
      const double h = g.voxel_size, lo = -a.band_out * h;
      const Reference ref(mesh.value(), g);
      // Samples of the stored region: voxel centres whose exact value is above the far exterior, and points
      // uniform in the region's voxels kept where the exact distance is (so a thin or flat mesh in a large
      // box costs no more). The references are evaluated in parallel, in batches drawn in order from one
      // seed.
      std::mt19937_64 rng(1);
      std::vector<size_t> region;
      for (size_t v = 0; v < ex.count(); ++v)
        if (ex.values[v] > float(lo)) region.push_back(v);
      std::uniform_int_distribution<size_t> pick(0, std::max<size_t>(region.size(), 1) - 1);
      std::uniform_real_distribution<double> jitter(-0.5, 0.5);
      // Draws candidates in batches until `want` are kept or `budget` were drawn; returns how many were
      // drawn.
      auto sample = [&](size_t want, size_t budget, const std::function<Vec3()>& draw,
                        const std::function<bool(bool, double)>& keep, std::vector<Vec3>& kept_p,
                        std::vector<double>& kept_r, size_t* rejected_unresolved) {
        size_t drawn = 0;
        std::vector<Vec3> batch;
        std::vector<double> rs;
        std::vector<uint8_t> resolved;
        while (kept_p.size() < want && drawn < budget && !region.empty()) {
          const size_t n = std::min(budget - drawn, std::max<size_t>(1024, 2 * (want - kept_p.size())));
          batch.resize(n);
          for (Vec3& q : batch) q = draw();
          rs.assign(n, 0);
          resolved.assign(n, 0);
          tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i) resolved[i] = ref(batch[i], &rs[i]);
          });
          for (size_t i = 0; i < n && kept_p.size() < want; ++i) {
            ++drawn;
            if (!resolved[i] && rejected_unresolved) ++*rejected_unresolved;
            if (!keep(resolved[i], rs[i])) continue;
            kept_p.push_back(batch[i]);
            kept_r.push_back(rs[i]);
          }
        }
        return drawn;
      };
      std::vector<Vec3> centre_p;
      std::vector<double> centre_ref;
      size_t unresolved = 0;
      const size_t drawn = sample(
          std::min(a.samples, region.size()), 4 * a.samples,
          [&] {
            return g.corner_local(region[pick(rng)]) + Vec3{0.5, 0.5, 0.5};
          },
          [](bool resolved, double) { return resolved; }, centre_p, centre_ref, &unresolved);
      std::vector<size_t> centres(centre_p.size());
      for (size_t s = 0; s < centres.size(); ++s)
        centres[s] = size_t(centre_p[s].x) +
                     size_t(g.nx) * (size_t(centre_p[s].y) + size_t(g.ny) * size_t(centre_p[s].z));
      const double unresolved_share = drawn ? double(unresolved) / double(drawn) : 0;
      std::vector<Vec3> points;
      std::vector<double> point_ref;
      sample(
          a.samples, 50 * a.samples,
          [&] {
            const Vec3 c = g.corner_local(region[pick(rng)]) + Vec3{0.5, 0.5, 0.5};
            const Vec3 q = c + Vec3{jitter(rng), jitter(rng), jitter(rng)};
            // Between the outermost centres, where trilinear lookups are defined.
            return Vec3{std::clamp(q.x, 0.5, g.nx - 0.5), std::clamp(q.y, 0.5, g.ny - 0.5),
                        std::clamp(q.z, 0.5, g.nz - 0.5)};
          },
          [&](bool resolved, double r) { return resolved && r > lo; }, points, point_ref, nullptr);
      if (ref.assembly() && !a.json && !a.csv)
        std::fprintf(
            stderr,
            "bench accuracy: %s is an assembly: measured to its union's boundary; %.1f%% of the sampled "
            "centres are unresolved (their nearest face point is buried) and left out\n",
            name.c_str(), 100 * unresolved_share);
      for (const std::string& m : a.methods) {
        VoxmapData map;
        Row row;
        row.mesh = name, row.method = m, row.resolution = res, row.h = h;
        std::vector<double> times;
        for (int r = 0; r < std::max(1, a.repeats); ++r) {
          const uint64_t base = reset_peak();
          const auto t0 = std::chrono::steady_clock::now();
          double convert = -1;
          if (m == "openvdb") {
            map = ex;  // the grid; values replaced by OpenVDB's (timed: its conversion alone)
            map.values = openvdb_signed_distance(mesh.value(), ex, a.band_out, &convert);
          } else {
            VoxelizeOptions o = opt;
            parse_method(m, &o.method);
            auto built = voxelize(mesh.value(), o);
            if (!built.ok()) return fail(path + ": " + built.status().message());
            map = std::move(built).value();
          }
          times.push_back(convert >= 0
                              ? convert
                              : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          row.peak = std::max(row.peak, peak_bytes(base));
        }
        std::sort(times.begin(), times.end());
        row.seconds = times[times.size() / 2];
        for (int k = 0; k < 3; ++k) row.dims[k] = map.dims[k];
        // OpenVDB's far exterior is its background (band); clamp it like ours for the comparison.
        for (float& v : map.values) v = std::max(v, float(lo));
        // Voxel centres.
        std::vector<double> err(centres.size());
        size_t wrong = 0;
        const double bins[] = {-a.band_out, 0, 1, 2, 4, 8, 16, HUGE_VAL};
        std::vector<std::vector<double>> by_bin(7);
        size_t sealed = 0;
        for (size_t s = 0; s < centres.size(); ++s) {
          const double v = map.values[centres[s]];
          const bool sealed_here = ref.assembly() && v > 0 && centre_ref[s] < 0;
          sealed += sealed_here;
          const double r = sealed_here ? -centre_ref[s] : std::max(lo, centre_ref[s]);
          err[s] = std::fabs(v - r) / h;
          const bool wrong_here = (r > 1e-3 * h && v <= 0) || (r < -1e-3 * h && v > 0);
          wrong += wrong_here;
          const double env = envelope(m, r / h, ref.kind());
          if (env >= 0 && (err[s] > env || wrong_here)) {
            if (!row.violations++) {
              char buf[200];
              std::snprintf(buf, sizeof buf,
                            "voxel %zu: value %.6g, exact %.6g (error %.4f voxels, envelope %.4f)",
                            centres[s], v, r, err[s], env);
              row.first_violation = buf;
            }
          }
          for (int b = 0; b < 7; ++b)
            if (r / h >= bins[b] && r / h < bins[b + 1]) by_bin[size_t(b)].push_back(err[s]);
        }
        row.centre = stats_of(err);
        row.wrong_side = centres.empty() ? 0 : double(wrong) / double(centres.size());
        row.sealed = centres.empty() ? 0 : double(sealed) / double(centres.size());
        row.unresolved = unresolved_share;
        row.by_depth = nlohmann::json::array();
        for (int b = 0; b < 7; ++b) {
          const size_t count = by_bin[size_t(b)].size();
          const Stats st = stats_of(by_bin[size_t(b)]);
          row.by_depth.push_back(
              {{"from_voxels", bins[b]},
               {"to_voxels", std::isinf(bins[b + 1]) ? nlohmann::json(nullptr) : nlohmann::json(bins[b + 1])},
               {"count", count},
               {"max_error_voxels", st.max},
               {"rms_error_voxels", st.rms}});
        }
        // Arbitrary points, through the runtime's lookups on the encoded map.
        const std::string bytes = encode_voxmap(map, VS_ENCODING_F32);
        vs_voxmap view;
        if (vs_voxmap_open(bytes.data(), bytes.size(), 0, &view) != VS_OK)
          return fail("bench accuracy: encoding failed");
        std::vector<double> en(points.size()), et(points.size());
        for (size_t s = 0; s < points.size(); ++s) {
          const Vec3 w = g.origin + points[s] * h;
          const double pw[3] = {w.x, w.y, w.z};
          // A sealed void (see above) is measured by its distance to the void's wall.
          const double vn = vs_voxmap_sample_nearest(&view, pw), vt = vs_voxmap_sample_trilinear(&view, pw);
          const double r = point_ref[s];
          en[s] = std::fabs(vn - (ref.assembly() && vn > 0 && r < 0 ? -r : std::max(lo, r))) / h;
          et[s] = std::fabs(vt - (ref.assembly() && vt > 0 && r < 0 ? -r : std::max(lo, r))) / h;
        }
        row.nearest = stats_of(en);
        row.trilinear = stats_of(et);
        rows.push_back(std::move(row));
        if (!a.json && !a.csv) {
          const Row& r = rows.back();
          if (rows.size() == 1)
            std::printf(
                "| mesh | N | grid | method | median s | peak MB | max err (vox) | rms | p99 | wrong side | "
                "nearest p99 | trilinear p99 "
                "|\n|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
          std::printf(
              "| %s | %d | %ux%ux%u | %s | %.3f | %.0f | %.4f | %.4f | %.4f | %.4f%% | %.3f | %.3f |\n",
              r.mesh.c_str(), r.resolution, r.dims[0], r.dims[1], r.dims[2], r.method.c_str(), r.seconds,
              double(r.peak) / 1e6, r.centre.max, r.centre.rms, r.centre.p99, 100 * r.wrong_side,
              r.nearest.p99, r.trilinear.p99);
          std::fflush(stdout);
        }
      }
    }
  }
  size_t violations = 0;
  for (const Row& r : rows) {
    violations += r.violations;
    if (a.check && r.violations)
      std::fprintf(
          stderr,
          "bench accuracy: %s at %d, %s leaves its envelope at %zu of the sampled centres; first: %s\n",
          r.mesh.c_str(), r.resolution, r.method.c_str(), r.violations, r.first_violation.c_str());
  }
  if (a.json) {
    nlohmann::json out{{"rows", nlohmann::json::array()}};
    for (const Row& r : rows)
      out["rows"].push_back({{"mesh", r.mesh},
                             {"method", r.method},
                             {"resolution", r.resolution},
                             {"grid", {r.dims[0], r.dims[1], r.dims[2]}},
                             {"voxel_size", r.h},
                             {"seconds", r.seconds},
                             {"peak_memory_bytes", r.peak},
                             {"max_error_voxels", r.centre.max},
                             {"rms_error_voxels", r.centre.rms},
                             {"p99_error_voxels", r.centre.p99},
                             {"max_error", r.centre.max * r.h},
                             {"rms_error", r.centre.rms * r.h},
                             {"p99_error", r.centre.p99 * r.h},
                             {"wrong_side_fraction", r.wrong_side},
                             {"unresolved_fraction", r.unresolved},
                             {"sealed_fraction", r.sealed},
                             {"nearest",
                              {{"max_error_voxels", r.nearest.max},
                               {"rms_error_voxels", r.nearest.rms},
                               {"p99_error_voxels", r.nearest.p99}}},
                             {"trilinear",
                              {{"max_error_voxels", r.trilinear.max},
                               {"rms_error_voxels", r.trilinear.rms},
                               {"p99_error_voxels", r.trilinear.p99}}},
                             {"error_by_depth", r.by_depth},
                             {"envelope_violations", r.violations}});
    std::printf("%s\n", out.dump(2).c_str());
  } else if (a.csv) {
    std::printf(
        "mesh,method,resolution,seconds,peak_memory_bytes,max_error_voxels,rms_error_voxels,p99_error_voxels,"
        "wrong_side_fraction,nearest_p99_error_voxels,trilinear_p99_error_voxels\n");
    for (const Row& r : rows)
      std::printf("%s,%s,%d,%.6f,%llu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", r.mesh.c_str(), r.method.c_str(),
                  r.resolution, r.seconds, (unsigned long long)r.peak, r.centre.max, r.centre.rms,
                  r.centre.p99, r.wrong_side, r.nearest.p99, r.trilinear.p99);
  }
  return a.check && violations ? 1 : 0;
}

}  // namespace voxshell::cli

// The voxmap methods' speed and accuracy (`voxshell bench accuracy`): for each mesh, resolution and method,
// the build time (median of R runs), the peak memory of a run, and the error of the stored distances against
// the exact signed distance to the triangles, computed here in double (a BVH in grid-local coordinates, the
// sign from the generalized winding number):
//   - at N random voxel centers of the stored region (the interior and the exterior band): maximum, RMS and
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
// --check holds each method to the envelope it states, at every sampled center (d the exact depth in voxels):
//   exact within 1e-4 voxel; edt within sqrt(3) voxels (never below exact by more than rounding);
//   chamfer within sqrt(3) + 0.106 (|d| + sqrt(3)/2) voxels, chamfer5 within sqrt(3) + 0.049 (|d| +
//   sqrt(3)/2): the path from the surface voxel holding the closest point is at most sqrt(3)/2 longer than d,
//   its seed at most sqrt(3)/2 from the surface (together sqrt(3)), and the mask overstates that path by its
//   relative error; none of them on the wrong side.
#include "benchmarks/accuracy_bench.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "benchmarks/openvdb_reference.h"
#include "core/proc_stats.h"
#include "core/stats.h"
#include "core/strings.h"
#include "formats/mesh.h"
#include "formats/voxmap_file.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/edge_runs.h"
#include "voxelizer/fast_winding_number.h"
#include "voxelizer/grid.h"
#include "voxelizer/union_boundary.h"
#include "voxelizer/voxelize.h"
#include "voxshell/voxmap.h"

namespace voxshell::bench {
namespace {

ErrorStats stats_of(std::vector<double>& e) {
  ErrorStats s;
  if (e.empty()) return s;
  double sum2 = 0;
  for (double x : e) s.max = std::max(s.max, x), sum2 += x * x;
  s.rms = std::sqrt(sum2 / double(e.size()));
  s.p99 = quantile(e, 0.99);
  return s;
}

// The exact signed distance in mesh units at grid-local points (voxel units).
// An assembly of overlapping parts is measured to the boundary of their union: outside the union that is the
// distance to the nearest triangle (the nearest point of the union lies on some part's surface, outside the
// others); inside, the nearest triangle point q is the answer when it lies on the union's boundary (inside no
// other part), since every boundary point lies on some triangle. When q is buried inside another part the
// true depth is larger and not known here: such a sample is "unresolved" and left out (the rows count them).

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

// The samples one mesh and grid are measured at: voxel centers whose exact value is above the far exterior,
// and points uniform in the stored region's voxels (so a thin or flat mesh in a large box costs no more),
// each with its reference distance. Drawn in batches, in order, from one seed; the references evaluated in
// parallel.
struct Samples {
  std::vector<size_t> centers;  // voxel indices
  std::vector<double> center_ref;
  std::vector<Vec3> points;  // grid-local
  std::vector<double> point_ref;
  double unresolved_share = 0;  // of the centers drawn, those whose reference is unresolved
};

Samples draw_samples(const Reference& ref, const VoxmapData& ex, const GridSpec& g, size_t want, double lo) {
  std::mt19937_64 rng(1);
  std::vector<size_t> region;
  for (size_t v = 0; v < ex.count(); ++v)
    if (ex.values[v] > float(lo)) region.push_back(v);
  std::uniform_int_distribution<size_t> pick(0, std::max<size_t>(region.size(), 1) - 1);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  // Draws candidates in batches until `count` are kept or `budget` were drawn; returns how many were drawn.
  auto sample = [&](size_t count, size_t budget, const std::function<Vec3()>& draw,
                    const std::function<bool(bool, double)>& keep, std::vector<Vec3>& kept_p,
                    std::vector<double>& kept_r, size_t* rejected_unresolved) {
    size_t drawn = 0;
    std::vector<Vec3> batch;
    std::vector<double> rs;
    std::vector<uint8_t> resolved;
    while (kept_p.size() < count && drawn < budget && !region.empty()) {
      const size_t n = std::min(budget - drawn, std::max<size_t>(1024, 2 * (count - kept_p.size())));
      batch.resize(n);
      for (Vec3& q : batch) q = draw();
      rs.assign(n, 0);
      resolved.assign(n, 0);
      tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) resolved[i] = ref(batch[i], &rs[i]);
      });
      for (size_t i = 0; i < n && kept_p.size() < count; ++i) {
        ++drawn;
        if (!resolved[i] && rejected_unresolved) ++*rejected_unresolved;
        if (!keep(resolved[i], rs[i])) continue;
        kept_p.push_back(batch[i]);
        kept_r.push_back(rs[i]);
      }
    }
    return drawn;
  };
  Samples s;
  std::vector<Vec3> center_p;
  size_t unresolved = 0;
  const size_t drawn = sample(
      std::min(want, region.size()), 4 * want,
      [&] {
        return g.corner_local(region[pick(rng)]) + Vec3{0.5, 0.5, 0.5};
      },
      [](bool resolved, double) { return resolved; }, center_p, s.center_ref, &unresolved);
  s.centers.resize(center_p.size());
  for (size_t i = 0; i < s.centers.size(); ++i)
    s.centers[i] =
        size_t(center_p[i].x) + size_t(g.nx) * (size_t(center_p[i].y) + size_t(g.ny) * size_t(center_p[i].z));
  s.unresolved_share = drawn ? double(unresolved) / double(drawn) : 0;
  sample(
      want, 50 * want,
      [&] {
        const Vec3 c = g.corner_local(region[pick(rng)]) + Vec3{0.5, 0.5, 0.5};
        const Vec3 q = c + Vec3{jitter(rng), jitter(rng), jitter(rng)};
        // Between the outermost centers, where trilinear lookups are defined.
        return Vec3{std::clamp(q.x, 0.5, g.nx - 0.5), std::clamp(q.y, 0.5, g.ny - 0.5),
                    std::clamp(q.z, 0.5, g.nz - 0.5)};
      },
      [&](bool resolved, double r) { return resolved && r > lo; }, s.points, s.point_ref, nullptr);
  return s;
}

// One method's voxmap on the shared grid, built `repeats` times: the median time and the largest peak.
StatusOr<VoxmapData> build_timed(const TriangleMesh& mesh, const VoxelizeOptions& opt, const VoxmapData& ex,
                                 const std::string& m, int repeats, AccuracyRow& row) {
  VoxmapData map;
  std::vector<double> times;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const uint64_t base = reset_peak_resident();
    const auto t0 = std::chrono::steady_clock::now();
    double convert = -1;
    if (m == "openvdb") {
      map = ex;  // the grid; values replaced by OpenVDB's (timed: its conversion alone)
      map.values = openvdb_signed_distance(mesh, ex, opt.band_out, &convert);
    } else {
      VoxelizeOptions o = opt;
      parse_method(m, &o.method);
      ASSIGN_OR_RETURN(map, voxelize(mesh, o));
    }
    times.push_back(convert >= 0
                        ? convert
                        : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    const uint64_t peak = peak_resident_bytes();
    row.peak = std::max(row.peak, peak > base ? peak - base : 0);
  }
  row.seconds = median(times);
  for (int k = 0; k < 3; ++k) row.dims[k] = map.dims[k];
  return map;
}

// The errors at the sampled voxel centers, by depth, and the envelope's violations.
void center_errors(const VoxmapData& map, const Samples& s, const Reference& ref, double band_out,
                   AccuracyRow& row) {
  const double h = row.h, lo = -band_out * h;
  std::vector<double> err(s.centers.size());
  size_t wrong = 0, sealed = 0;
  const double bins[] = {-band_out, 0, 1, 2, 4, 8, 16, HUGE_VAL};
  std::vector<std::vector<double>> by_bin(7);
  for (size_t i = 0; i < s.centers.size(); ++i) {
    const double v = map.values[s.centers[i]];
    // A sealed void (voxmap inside, reference outside) is measured by its distance to the void's wall.
    const bool sealed_here = ref.assembly() && v > 0 && s.center_ref[i] < 0;
    sealed += sealed_here;
    const double r = sealed_here ? -s.center_ref[i] : std::max(lo, s.center_ref[i]);
    err[i] = std::fabs(v - r) / h;
    const bool wrong_here = (r > 1e-3 * h && v <= 0) || (r < -1e-3 * h && v > 0);
    wrong += wrong_here;
    const double env = accuracy_envelope(row.method, r / h, ref.kind());
    if (env >= 0 && (err[i] > env || wrong_here) && !row.violations++) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "voxel %zu: value %.6g, exact %.6g (error %.4f voxels, envelope %.4f)",
                    s.centers[i], v, r, err[i], env);
      row.first_violation = buf;
    }
    for (int b = 0; b < 7; ++b)
      if (r / h >= bins[b] && r / h < bins[b + 1]) by_bin[size_t(b)].push_back(err[i]);
  }
  row.center = stats_of(err);
  row.wrong_side = s.centers.empty() ? 0 : double(wrong) / double(s.centers.size());
  row.sealed = s.centers.empty() ? 0 : double(sealed) / double(s.centers.size());
  for (int b = 0; b < 7; ++b) {
    const ErrorStats st = stats_of(by_bin[size_t(b)]);
    row.by_depth.push_back({bins[b], bins[b + 1], by_bin[size_t(b)].size(), st.max, st.rms});
  }
}

// The errors at the sampled points, through the runtime's lookups on the encoded voxmap.
Status point_errors(const VoxmapData& map, const GridSpec& g, const Samples& s, const Reference& ref,
                    double band_out, AccuracyRow& row) {
  const double h = g.voxel_size, lo = -band_out * h;
  const std::string bytes = encode_voxmap(map, VS_ENCODING_F32);
  vs_voxmap view;
  if (vs_voxmap_open(bytes.data(), bytes.size(), 0, &view) != VS_OK)
    return Status{Code::kInternal, "the encoded voxmap does not open"};
  std::vector<double> en(s.points.size()), et(s.points.size());
  for (size_t i = 0; i < s.points.size(); ++i) {
    const Vec3 w = g.origin + s.points[i] * h;
    const double pw[3] = {w.x, w.y, w.z};
    const double vn = vs_voxmap_sample_nearest(&view, pw), vt = vs_voxmap_sample_trilinear(&view, pw);
    const double r = s.point_ref[i];
    en[i] = std::fabs(vn - (ref.assembly() && vn > 0 && r < 0 ? -r : std::max(lo, r))) / h;
    et[i] = std::fabs(vt - (ref.assembly() && vt > 0 && r < 0 ? -r : std::max(lo, r))) / h;
  }
  row.nearest = stats_of(en);
  row.trilinear = stats_of(et);
  return Status::Ok();
}

GridSpec grid_of(const VoxmapData& m) {
  GridSpec g;
  g.nx = m.dims[0], g.ny = m.dims[1], g.nz = m.dims[2];
  g.origin = m.origin;
  g.voxel_size = m.voxel_size;
  return g;
}

}  // namespace

// The envelope of a method at exact depth d (voxels); negative: none is stated (OpenVDB).
// An assembly of closed parts is exact to its union's boundary but for faces within the contact tolerance of
// another part (voxelizer/union_boundary.h): 0.02 voxel more. Open parts have no inside and the union of
// such an assembly has no stated bound.
double accuracy_envelope(const std::string& m, double d, Assembly assembly) {
  if (assembly == Assembly::kOpenParts) return -1;
  if (assembly == Assembly::kClosedParts && m != "openvdb")
    return accuracy_envelope(m, d, Assembly::kNone) + 0.02;
  if (m == "exact") return 1e-4;
  if (m == "edt") return std::sqrt(3.0) + 1e-4;
  const double half_diagonal = std::sqrt(3.0) / 2;
  if (m == "chamfer") return std::sqrt(3.0) + 0.106 * (std::fabs(d) + half_diagonal);
  if (m == "chamfer5") return std::sqrt(3.0) + 0.049 * (std::fabs(d) + half_diagonal);
  return -1;
}

StatusOr<std::vector<AccuracyRow>> measure_accuracy(const AccuracyOptions& a,
                                                    const std::function<void(const AccuracyRow&)>& on_row,
                                                    const std::function<void(const std::string&)>& on_note) {
  for (const std::string& m : a.methods) {
    vs_method vm;
    if (m != "openvdb" && !parse_method(m, &vm))
      return Status{Code::kInvalidInput,
                    "unknown method \"" + m + "\" (exact, edt, chamfer, chamfer5, openvdb)", "methods"};
  }
  std::vector<AccuracyRow> rows;
  for (const std::string& path : a.meshes) {
    ASSIGN_OR_RETURN(const TriangleMesh mesh, load_mesh(path));
    const std::string name = path.substr(path.find_last_of('/') + 1);
    for (int res : a.resolutions) {
      VoxelizeOptions opt;
      opt.resolution = res;
      opt.band_out = a.band_out;
      opt.sign = a.winding ? SignMode::kWinding : SignMode::kFlood;
      // The grid every method shares, and the exact reference on it.
      opt.method = VS_METHOD_EXACT;
      auto probe = voxelize(mesh, opt);
      if (!probe.ok()) return probe.status().prefixed(path);
      const VoxmapData& ex = probe.value();
      const GridSpec g = grid_of(ex);
      const Reference ref(mesh, g);
      const Samples samples = draw_samples(ref, ex, g, a.samples, -a.band_out * g.voxel_size);
      if (ref.assembly() && on_note) {
        char buf[300];
        std::snprintf(
            buf, sizeof buf,
            "%s is an assembly: measured to its union's boundary; %.1f%% of the sampled centers are "
            "unresolved (their nearest face point is buried) and left out",
            name.c_str(), 100 * samples.unresolved_share);
        on_note(buf);
      }
      for (const std::string& m : a.methods) {
        AccuracyRow row;
        row.mesh = name, row.method = m, row.resolution = res, row.h = g.voxel_size;
        row.unresolved = samples.unresolved_share;
        auto built = build_timed(mesh, opt, ex, m, a.repeats, row);
        if (!built.ok()) return built.status().prefixed(path);
        VoxmapData& map = built.value();
        // OpenVDB's far exterior is its background (band); clamp it like ours for the comparison.
        for (float& v : map.values) v = std::max(v, float(-a.band_out * g.voxel_size));
        center_errors(map, samples, ref, a.band_out, row);
        RETURN_IF_ERROR(point_errors(map, g, samples, ref, a.band_out, row));
        if (on_row) on_row(row);
        rows.push_back(std::move(row));
      }
    }
  }
  return rows;
}

std::string accuracy_table_header() {
  return "| mesh | N | grid | method | median s | peak MB | max err (vox) | rms | p99 | wrong side | nearest "
         "p99 | "
         "trilinear p99 |\n|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
}

std::string accuracy_table_row(const AccuracyRow& r) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "| %s | %d | %ux%ux%u | %s | %.3f | %.0f | %.4f | %.4f | %.4f | %.4f%% | %.3f | %.3f |\n",
                r.mesh.c_str(), r.resolution, r.dims[0], r.dims[1], r.dims[2], r.method.c_str(), r.seconds,
                double(r.peak) / 1e6, r.center.max, r.center.rms, r.center.p99, 100 * r.wrong_side,
                r.nearest.p99, r.trilinear.p99);
  return buf;
}

nlohmann::json accuracy_json(const std::vector<AccuracyRow>& rows) {
  nlohmann::json out{{"rows", nlohmann::json::array()}};
  for (const AccuracyRow& r : rows) {
    nlohmann::json bins = nlohmann::json::array();
    for (const DepthBin& b : r.by_depth)
      bins.push_back({{"from_voxels", b.from},
                      {"to_voxels", std::isinf(b.to) ? nlohmann::json(nullptr) : nlohmann::json(b.to)},
                      {"count", b.count},
                      {"max_error_voxels", b.max},
                      {"rms_error_voxels", b.rms}});
    auto stats = [](const ErrorStats& s) {
      return nlohmann::json{
          {"max_error_voxels", s.max}, {"rms_error_voxels", s.rms}, {"p99_error_voxels", s.p99}};
    };
    out["rows"].push_back({{"mesh", r.mesh},
                           {"method", r.method},
                           {"resolution", r.resolution},
                           {"grid", {r.dims[0], r.dims[1], r.dims[2]}},
                           {"voxel_size", r.h},
                           {"seconds", r.seconds},
                           {"peak_memory_bytes", r.peak},
                           {"max_error_voxels", r.center.max},
                           {"rms_error_voxels", r.center.rms},
                           {"p99_error_voxels", r.center.p99},
                           {"max_error", r.center.max * r.h},
                           {"rms_error", r.center.rms * r.h},
                           {"p99_error", r.center.p99 * r.h},
                           {"wrong_side_fraction", r.wrong_side},
                           {"unresolved_fraction", r.unresolved},
                           {"sealed_fraction", r.sealed},
                           {"nearest", stats(r.nearest)},
                           {"trilinear", stats(r.trilinear)},
                           {"error_by_depth", bins},
                           {"envelope_violations", r.violations}});
  }
  return out;
}

std::vector<std::string> accuracy_violations(const std::vector<AccuracyRow>& rows) {
  std::vector<std::string> out;
  for (const AccuracyRow& r : rows)
    if (r.violations)
      out.push_back(r.mesh + " at " + std::to_string(r.resolution) + ", " + r.method +
                    " leaves its envelope at " + std::to_string(r.violations) +
                    " of the sampled centers; first: " + r.first_violation);
  return out;
}

StatusOr<std::vector<int>> parse_resolutions(const std::string& list, int max) {
  std::vector<int> out;
  for (const std::string& r : split_list(list)) {
    char* end = nullptr;
    const long v = std::strtol(r.c_str(), &end, 10);
    if (*end || v < 8 || v > max)
      return Status{Code::kInvalidInput,
                    "resolutions takes numbers 8.." + std::to_string(max) + ", got \"" + r + "\"",
                    "resolutions"};
    out.push_back(int(v));
  }
  if (out.empty()) return Status{Code::kInvalidInput, "resolutions is empty", "resolutions"};
  return out;
}

std::string accuracy_csv(const std::vector<AccuracyRow>& rows) {
  std::string out =
      "mesh,method,resolution,seconds,peak_memory_bytes,max_error_voxels,rms_error_voxels,p99_error_voxels,"
      "wrong_side_fraction,nearest_p99_error_voxels,trilinear_p99_error_voxels\n";
  for (const AccuracyRow& r : rows) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s,%s,%d,%.6f,%llu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", r.mesh.c_str(),
                  r.method.c_str(), r.resolution, r.seconds, (unsigned long long)r.peak, r.center.max,
                  r.center.rms, r.center.p99, r.wrong_side, r.nearest.p99, r.trilinear.p99);
    out += buf;
  }
  return out;
}

}  // namespace voxshell::bench

// voxshell bench stability: every numerical extreme that issue 5 names, as a case with a stated expectation,
// measured and checked. The offline cases compare exact voxmaps of boxes with the box's closed-form signed
// distance (so a case fails on any error above float storage, not only on NaN); the runtime cases drive the
// haptic tick (vs_sim) with a cube on a table.
#include "cli/bench_stability.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/common.h"
#include "formats/analytic_shapes.h"
#include "formats/pointshell_file.h"
#include "formats/voxmap_file.h"
#include "pointshell/point_shell.h"
#include "voxelizer/voxelize.h"
#include "voxshell/simulation.h"

namespace voxshell::cli {
namespace {

struct Row {
  std::string group, name, expected, measured;
  bool ok = false;
};

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

// Error of a voxmap against the box [lo, hi]: the largest |stored - closed form| over every voxel, in voxels
// (the closed form clamped to -band_out outside, as stored), and the voxels on the wrong side.
struct BoxError {
  double max_voxels = 0;
  size_t wrong_side = 0, interior = 0;
  bool finite = true;
};
BoxError box_error(const VoxmapData& m, Vec3 lo, Vec3 hi) {
  BoxError e;
  const double h = m.voxel_size;
  for (uint32_t k = 0; k < m.dims[2]; ++k)
    for (uint32_t j = 0; j < m.dims[1]; ++j)
      for (uint32_t i = 0; i < m.dims[0]; ++i) {
        const size_t v = i + size_t(m.dims[0]) * (j + size_t(m.dims[1]) * k);
        const Vec3 c = m.origin + Vec3{(i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h};
        const double want = std::max(shapes::box_signed_distance(c, lo, hi), -m.band_out * h);
        const double got = m.values[v];
        if (!std::isfinite(got)) e.finite = false;
        e.max_voxels = std::max(e.max_voxels, std::fabs(got - want) / h);
        if (std::fabs(want) > 1e-6 * h && (got > 0) != (want > 0)) ++e.wrong_side;
        e.interior += m.classes[v] == VS_VOXEL_INTERIOR;
      }
  return e;
}

// Float storage: values are float32 in mesh units, depths up to ~20 voxels: 20 * 2^-24 relative, with room.
constexpr double kExactTol = 1e-5;

Row exact_box_case(
    const std::string& name, const std::string& what, const TriangleMesh& mesh, Vec3 lo, Vec3 hi,
    VoxelizeOptions opt,
    std::function<std::string(const VoxmapData&, const VoxelizeReport&, bool*)> extra = nullptr) {
  Row r{"voxmap", name, what, "", false};
  VoxelizeReport rep;
  auto m = voxelize(mesh, opt, &rep);
  if (!m.ok()) {
    r.measured = "error: " + m.status().message();
    return r;
  }
  const BoxError e = box_error(m.value(), lo, hi);
  r.ok = e.finite && e.max_voxels <= kExactTol && e.wrong_side == 0;
  r.measured = fmt("max error %.2e voxel, %zu wrong side, %ux%ux%u grid%s", e.max_voxels, e.wrong_side,
                   m->dims[0], m->dims[1], m->dims[2], e.finite ? "" : ", NON-FINITE values");
  if (extra) {
    bool ok = true;
    r.measured += extra(m.value(), rep, &ok);
    r.ok = r.ok && ok;
  }
  return r;
}

TriangleMesh transformed(TriangleMesh m, double scale, Vec3 offset) {
  for (auto& p : m.vertices) p = p * scale + offset;
  return m;
}

// Every triangle split around a point 1e-8 of its edges from its first corner: two slivers and a normal
// triangle, no T-junction (the old edges stay whole).
TriangleMesh with_slivers(const TriangleMesh& in, double* aspect) {
  TriangleMesh m;
  m.vertices = in.vertices;
  *aspect = 0;
  for (const auto& t : in.triangles) {
    const Vec3 a = in.vertices[t[0]], b = in.vertices[t[1]], c = in.vertices[t[2]];
    const uint32_t p = uint32_t(m.vertices.size());
    m.vertices.push_back(a + (b - a) * 1e-8 + (c - a) * 1e-8);
    const std::array<uint32_t, 3> parts[3] = {{t[0], t[1], p}, {t[1], t[2], p}, {t[2], t[0], p}};
    for (const auto& q : parts) {
      m.triangles.push_back(q);
      const Vec3 x = m.vertices[q[0]], y = m.vertices[q[1]], z = m.vertices[q[2]];
      const double longest = std::max({norm(y - x), norm(z - y), norm(x - z)});
      const double area2 = norm(cross(y - x, z - x));
      if (area2 > 0) *aspect = std::max(*aspect, longest * longest / area2);  // longest edge / height
    }
  }
  return m;
}

uint64_t peak_rss() {
  std::ifstream f("/proc/self/status");
  std::string key;
  while (f >> key) {
    uint64_t kb = 0;
    if (key == "VmHWM:" && f >> kb) return kb * 1024;
  }
  return 0;
}

std::vector<Row> voxmap_cases(bool build_largest) {
  std::vector<Row> rows;
  const Vec3 lo{0, 0, 0}, hi{1, 1, 1};
  const TriangleMesh cube = shapes::make_box(lo, hi);
  VoxelizeOptions opt;
  opt.resolution = 32;
  const std::string same =
      "the closed-form distance within 1e-5 voxel at every voxel, no voxel on the wrong side";
  rows.push_back(exact_box_case("unit cube (reference)", same, cube, lo, hi, opt));

  const Vec3 off{1e6 + 0.123456789, -1e6 - 0.987654321, 1e6 + 0.5};
  rows.push_back(
      exact_box_case("translated by 1e6", same, transformed(cube, 1, off), lo + off, hi + off, opt));
  for (double s : {1e-4, 1e4})
    rows.push_back(
        exact_box_case(fmt("scaled to %g", s), same, transformed(cube, s, {0, 0, 0}), lo * s, hi * s, opt));
  double aspect = 0;
  const TriangleMesh slivers = with_slivers(cube, &aspect);
  Row sl = exact_box_case("sliver triangles", same, slivers, lo, hi, opt);
  sl.measured += fmt("; aspect ratio up to %.1e", aspect);
  sl.ok = sl.ok && aspect >= 1e8 * 0.99;
  rows.push_back(sl);

  TriangleMesh junk = cube;
  for (size_t t = 0; t < 12; ++t) junk.triangles.push_back(cube.triangles[t]);  // every face twice
  junk.vertices.push_back((cube.vertices[0] + cube.vertices[1]) * 0.5);
  junk.triangles.push_back({0, 0, 1});                                   // two corners the same
  junk.triangles.push_back({0, uint32_t(junk.vertices.size() - 1), 1});  // three collinear corners
  junk.triangles.push_back({3, 3, 3});                                   // a point
  rows.push_back(exact_box_case("zero-area and duplicate faces", same, junk, lo, hi, opt));

  TriangleMesh flipped = cube;
  for (size_t t = 1; t < flipped.triangles.size(); t += 2)
    std::swap(flipped.triangles[t][1], flipped.triangles[t][2]);
  rows.push_back(
      exact_box_case("inconsistent orientation (half the faces flipped)", same, flipped, lo, hi, opt));

  // A wall 0.3 voxel thick: every voxel it meets is a surface voxel; none is interior.
  const double h = 1.0 / 32;
  const Vec3 wlo{0, 0, 0.5 - 0.15 * h}, whi{1, 1, 0.5 + 0.15 * h};
  rows.push_back(
      exact_box_case("wall 0.3 voxel thick", same + ", no interior voxel", shapes::make_box(wlo, whi), wlo,
                     whi, opt, [](const VoxmapData&, const VoxelizeReport& rep, bool* ok) {
                       *ok = rep.counts[2] == 0 && rep.counts[1] > 0;
                       return fmt("; %llu surface, %llu interior voxels", (unsigned long long)rep.counts[1],
                                  (unsigned long long)rep.counts[2]);
                     }));
  // A mesh a tenth of a voxel across.
  VoxelizeOptions tiny = opt;
  tiny.resolution = 0;
  tiny.voxel_size = 1.0;
  const Vec3 tlo{0.3, 0.3, 0.3}, thi{0.4, 0.4, 0.4};
  rows.push_back(exact_box_case("mesh a tenth of a voxel across", same + ", at least one surface voxel",
                                shapes::make_box(tlo, thi), tlo, thi, tiny,
                                [](const VoxmapData&, const VoxelizeReport& rep, bool* ok) {
                                  *ok = rep.counts[1] > 0;
                                  return fmt("; %llu surface voxels", (unsigned long long)rep.counts[1]);
                                }));

  // Holes: the cube without its top face.
  {
    Row r{
        "voxmap", "mesh with holes (cube without its top)",
        "flood mode warns and names --sign winding; winding mode calls interior >= 99% of the closed cube's "
        "interior voxels and nothing outside the cube",
        "", false};
    TriangleMesh open = cube;
    open.triangles.erase(open.triangles.begin() + 2, open.triangles.begin() + 4);  // the z = 1 face
    VoxelizeReport flood_rep;
    auto flood = voxelize(open, opt, &flood_rep);
    VoxelizeOptions w = opt;
    w.sign = SignMode::kWinding;
    auto wind = voxelize(open, w);
    auto closed = voxelize(cube, opt);
    if (flood.ok() && wind.ok() && closed.ok()) {
      const bool warned = find_warning(flood_rep.warnings, WarningCode::kFloodFillLeak) != nullptr;
      size_t both = 0, inside = 0, outside = 0;
      for (size_t v = 0; v < closed->count(); ++v) {
        const bool a = closed->classes[v] == VS_VOXEL_INTERIOR, b = wind->classes[v] == VS_VOXEL_INTERIOR;
        inside += a, both += a && b, outside += b && closed->classes[v] == VS_VOXEL_EXTERIOR;
      }
      const double agree = inside ? double(both) / double(inside) : 0;
      r.ok = warned && agree >= 0.99 && outside == 0;
      r.measured = fmt("flood: %s; winding: %.2f%% of %zu interior voxels, %zu outside",
                       warned ? "warned" : "NO WARNING", 100 * agree, inside, outside);
    } else {
      r.measured = "error";
    }
    rows.push_back(r);
  }

  // The largest grid: the resolution whose estimate still fits in the memory available now (built with
  // --build-largest, and then checked on a sample against the closed form), and twice that, refused before
  // anything is allocated.
  {
    Row r{"voxmap", "largest grid that fits, and one that does not",
          build_largest
              ? "the largest resolution the memory estimate admits builds, its peak memory within the "
                "estimate and "
                "a sample of 2 million voxels within 1e-5 voxel (plus float32 rounding) of the closed form; "
                "twice it is refused with an "
                "error that gives the estimate, without allocating"
              : "the largest resolution the memory estimate admits is reported (built with --build-largest); "
                "twice it is refused with an error that gives the estimate, without allocating",
          "", false};
    VoxelizeOptions big = opt;
    uint64_t avail = 0;
    {
      std::ifstream f("/proc/meminfo");
      std::string line;
      while (std::getline(f, line))
        if (line.rfind("MemAvailable:", 0) == 0) avail = std::stoull(line.substr(13)) * 1024;  // kB
    }
    const uint64_t limit = uint64_t(double(avail) * 0.9);
    auto estimate = [&](int n) {
      const uint64_t side = uint64_t(n) + 2 * uint64_t(std::ceil(opt.band_out) + 2);  // the margins, roughly
      return estimate_memory(side * side * side, cube.triangles.size(), VS_METHOD_EXACT, false);
    };
    int a = 32, b = 1 << 16;
    while (b - a > 1) {
      const int mid = (a + b) / 2;
      (estimate(mid) <= limit ? a : b) = mid;
    }
    big.resolution = 2 * a;
    const uint64_t before = peak_rss();
    auto refused = voxelize(cube, big);
    const uint64_t grew = peak_rss() - before;
    const bool says = !refused.ok() && refused.status().message().find("needs about") != std::string::npos;
    r.ok = says && grew < (uint64_t(64) << 20);
    std::string built;
    if (build_largest) {
      VoxelizeOptions fit = opt;
      fit.resolution = a;
      VoxelizeReport rep;
      const auto t0 = std::chrono::steady_clock::now();
      auto m = voxelize(cube, fit, &rep);
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const uint64_t peak = peak_rss() - before;
      if (!m.ok()) {
        r.ok = false;
        built = "NOT BUILT: " + m.status().message();
      } else {
        // A sample spread over the whole grid (a stride coprime with the dimensions).
        const VoxmapData& map = m.value();
        const double hv = map.voxel_size;
        const size_t count = map.count(), stride = count / 2000000 | 1;
        double worst = 0;
        size_t wrong = 0, sampled = 0, beyond = 0;
        for (size_t v = 0; v < count; v += stride, ++sampled) {
          const uint32_t i = uint32_t(v % map.dims[0]), j = uint32_t(v / map.dims[0] % map.dims[1]),
                         k = uint32_t(v / map.dims[0] / map.dims[1]);
          const Vec3 c = map.origin + Vec3{(i + 0.5) * hv, (j + 0.5) * hv, (k + 0.5) * hv};
          const double want = std::max(shapes::box_signed_distance(c, lo, hi), -map.band_out * hv);
          const double got = map.values[v];
          // float32 storage: half an ulp of depths up to half the grid, 608 voxels at 1216.
          const double err = std::isfinite(got) ? std::fabs(got - want) / hv : HUGE_VAL;
          worst = std::max(worst, err);
          beyond += err > kExactTol + std::fabs(want) / hv * 1.2e-7;
          wrong += std::fabs(want) > 1e-6 * hv && (got > 0) != (want > 0);
        }
        r.ok = r.ok && beyond == 0 && wrong == 0 && peak <= rep.memory_estimate;
        built =
            fmt("built %ux%ux%u (%.2f G voxels) in %.0f s, peak memory %.1f GiB of the estimated %.1f; "
                "%zu sampled voxels within %.1e voxel (%zu beyond 1e-5 + float32 rounding), %zu on the "
                "wrong side",
                map.dims[0], map.dims[1], map.dims[2], double(count) / 1e9, secs, double(peak) / (1 << 30),
                double(rep.memory_estimate) / (1 << 30), sampled, worst, beyond, wrong);
      }
    } else {
      built = "not built";
    }
    r.measured =
        fmt("fits: resolution %d (estimate %.1f GiB of %.1f GiB usable), %s; resolution %d: %s; peak memory "
            "grew %.1f MiB",
            a, double(estimate(a)) / (1 << 30), double(limit) / (1 << 30), built.c_str(), big.resolution,
            refused.ok() ? "BUILT" : refused.status().message().c_str(), double(grew) / (1 << 20));
    rows.push_back(r);
  }
  return rows;
}

// The runtime's table: a 40 x 40 x 10 cm slab (top face at z = 0) with 5 voxels of stored depth, and a 4 cm
// cube of 64 g as the shell.
struct Scene {
  std::string map_bytes, shell_bytes;
  vs_voxmap map{};
  vs_pointshell shell{};
  bool ok = false;
  double h = 0.002, band = 5;
  Scene() {
    VoxelizeOptions o;
    o.voxel_size = h;
    o.band_in = band;
    auto m = voxelize(shapes::make_box({-0.2, -0.2, -0.1}, {0.2, 0.2, 0}), o);
    PointShellOptions po;
    po.method = VS_SAMPLING_VOXEL;
    po.spacing = 0.002;
    po.density = 1000;
    auto s = build_point_shell(shapes::make_box({-0.02, -0.02, 0}, {0.02, 0.02, 0.04}), po);
    if (!m.ok() || !s.ok()) return;
    map_bytes = encode_voxmap(m.value(), VS_ENCODING_F32);
    shell_bytes = encode_pointshell(s.value());
    ok = vs_voxmap_open(map_bytes.data(), map_bytes.size(), 0, &map) == VS_OK &&
         vs_pointshell_open(shell_bytes.data(), shell_bytes.size(), 0, &shell) == VS_OK;
  }
};

vs_sim_config base_config() {
  vs_sim_config c{};
  c.dt = 1e-3;
  c.contact_stiffness = 20000;
  c.limits = {8, 0.5, 2000, 4000, 0, {0, 0, 0}};
  return c;
}

// A sim on the table with the cube's shell frame at `start`, at rest (null if the configuration is refused).
vs_sim* table_sim(const Scene& sc, const vs_sim_config& cfg, const vs_pose& start) {
  vs_sim* sim = nullptr;
  if (vs_sim_create(&cfg, &sc.shell, &sim) != VS_OK) return nullptr;
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}};
  vs_sim_add_voxmap(sim, &sc.map, &identity);
  vs_sim_reset(sim, &start);
  return sim;
}

double norm3(const double v[3]) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}
bool finite3(const double v[3]) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// The cube pushed onto the table (the handle 1 cm below its resting height) for `seconds`: whether every tick
// was finite, within the limits and error-free, the largest force, and the cube's speed at the end.
struct PushResult {
  bool created = false, clean = true;
  vs_status status = VS_OK;
  double max_force = 0, final_speed = 0, max_depth = 0;
  double first_peak = 0, last_peak = 0;  // the cube's fastest in the first and in the last second
};
PushResult push(const Scene& sc, const vs_sim_config& cfg, double seconds) {
  PushResult r;
  vs_sim* sim = nullptr;
  r.status = vs_sim_create(&cfg, &sc.shell, &sim);
  if (r.status != VS_OK) return r;
  r.created = true;
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}}, start{{0, 0, 0.002}, {1, 0, 0, 0}};
  vs_sim_add_voxmap(sim, &sc.map, &identity);
  vs_sim_reset(sim, &start);
  vs_body_state hand{};
  hand.p[2] = 0.02 - 0.01;
  hand.q[0] = 1;
  vs_sim_output o{};
  const long ticks = std::lround(seconds / cfg.dt);
  for (long k = 0; k < ticks; ++k) {
    if (vs_sim_tick(sim, &hand, &o) != VS_OK || o.error || !finite3(o.force) || !finite3(o.torque) ||
        norm3(o.force) > cfg.limits.max_force * (1 + 1e-12) ||
        norm3(o.torque) > cfg.limits.max_torque * (1 + 1e-12))
      r.clean = false;
    r.max_force = std::max(r.max_force, norm3(o.force));
    r.max_depth = std::max(r.max_depth, o.max_depth);
    const double t = (k + 1) * cfg.dt;
    if (t <= 1) r.first_peak = std::max(r.first_peak, norm3(o.object.v));
    if (t > seconds - 1) r.last_peak = std::max(r.last_peak, norm3(o.object.v));
  }
  r.final_speed = norm3(o.object.v);
  vs_sim_destroy(sim);

  return r;
}

std::vector<Row> runtime_cases() {
  std::vector<Row> rows;
  const Scene sc;
  if (!sc.ok) return {{"runtime", "scene", "builds", "could not build the table and the cube", false}};

  // Penetration far beyond the stored band: the depth saturates (band + the distance to the voxel's plane).
  {
    Row r{"runtime", "penetration 2x and 4x the stored band",
          "depth saturates at band + sqrt(3)/2 voxel, the same at both depths; forces finite", "", false};
    double depth[2] = {0, 0}, force[2] = {0, 0};
    bool fin = true;
    const double deep[2] = {2, 4};
    for (int q = 0; q < 2; ++q) {
      // The whole cube that deep (the slab is 10 cm thick: the cube's bottom stays inside it).
      const vs_pose at{{0, 0, -deep[q] * sc.band * sc.h - 0.04}, {1, 0, 0, 0}};
      vs_sim* sim = table_sim(sc, base_config(), at);
      vs_body_state hand{};
      hand.p[2] = at.p[2] + 0.02;
      hand.q[0] = 1;
      vs_sim_output o{};
      vs_sim_tick(sim, &hand, &o);
      depth[q] = o.max_depth, force[q] = norm3(o.contact_force);
      fin = fin && finite3(o.contact_force) && finite3(o.force) && !o.error;
      vs_sim_destroy(sim);
    }
    const double cap = (sc.band + std::sqrt(3.0) / 2) * sc.h;
    r.ok = fin && depth[0] <= cap * (1 + 1e-6) && depth[0] > 0 && std::fabs(depth[1] - depth[0]) <= 1e-9 &&
           std::fabs(force[1] - force[0]) <= 1e-9 * std::max(1.0, force[0]);
    r.measured = fmt("max depth %.4f / %.4f m (cap %.4f m), contact force %.2f / %.2f N", depth[0], depth[1],
                     cap, force[0], force[1]);
    rows.push_back(r);
  }

  // Stiffness and time step: the cube pushed onto the table for 3 s. Stable means every tick finite and
  // within the device's limits, and no energy gained: the cube's fastest in the last second below its fastest
  // in the first. (It does not come fully to rest: the lecture's coupling damps only along the handle's
  // offset and not when moving away, and the contact is frictionless and undamped, so a sideways sway stays;
  // its size is reported.) A configuration that vs_coupling_stable() rejects is refused at creation instead.
  const std::string stable_or_refused =
      "3 s pushed onto the table: every tick finite and within the limits, no energy gained (the fastest in "
      "the "
      "last second below the fastest in the first); or refused at creation as unstable";
  auto push_row = [&](const std::string& name, const vs_sim_config& cfg) {
    Row r{"runtime", name, stable_or_refused, "", false};
    const PushResult p = push(sc, cfg, 3.0);
    if (!p.created) {
      r.ok = p.status == VS_ERR_UNSTABLE;
      r.measured = std::string("refused: ") + vs_status_message(p.status);
    } else {
      r.ok = p.clean && p.last_peak < p.first_peak;
      r.measured =
          fmt("%s; largest force %.2f N, deepest %.4f m; fastest %.3f m/s in the first second, %.3f in "
              "the last",
              p.clean ? "clean" : "NOT CLEAN", p.max_force, p.max_depth, p.first_peak, p.last_peak);
    }
    rows.push_back(r);
  };
  for (double k : {10.0, 100.0, 1000.0, 2000.0}) {
    vs_sim_config cfg = base_config();
    cfg.limits.max_stiffness = k;  // the default coupling takes the device's stiffness
    push_row(fmt("coupling stiffness %g N/m (the device's maximum: 2000)", k), cfg);
  }
  for (double k : {10.0, 1e3, 2e4, 1e5, 1e6}) {
    vs_sim_config cfg = base_config();
    cfg.contact_stiffness = k;
    push_row(fmt("contact stiffness %g N/m", k), cfg);
  }
  for (double dt : {1e-4, 1e-3, 1e-2}) {
    vs_sim_config cfg = base_config();
    cfg.dt = dt;
    push_row(fmt("time step %g ms", dt * 1e3), cfg);
  }
  {
    vs_sim_config cfg = base_config();
    cfg.dt = 1e-2;
    cfg.contact_stiffness = 100;
    push_row("time step 10 ms, contact stiffness 100 N/m", cfg);
  }
  // A fast spin: the handle turns at 50 turns a second in free space.
  {
    Row r{"runtime", "handle spinning at 50 turns/s",
          "5 s: the orientation stays a unit quaternion (1e-9), output finite and within the limits", "",
          false};
    vs_sim_config cfg = base_config();
    vs_sim* sim = nullptr;
    vs_sim_create(&cfg, &sc.shell, &sim);
    const vs_pose start{{0, 0, 0.5}, {1, 0, 0, 0}};
    vs_sim_reset(sim, &start);
    const double w = 2 * M_PI * 50;
    double worst_q = 0, max_t = 0;
    bool clean = true;
    vs_sim_output o{};
    for (int k = 0; k < 5000; ++k) {
      const double a = w * k * cfg.dt / 2;
      vs_body_state hand{};
      hand.p[2] = 0.52;
      hand.q[0] = std::cos(a), hand.q[3] = std::sin(a);
      hand.w[2] = w;
      if (vs_sim_tick(sim, &hand, &o) != VS_OK || o.error || !finite3(o.force) || !finite3(o.torque) ||
          norm3(o.torque) > cfg.limits.max_torque * (1 + 1e-12))
        clean = false;
      const double qn = std::sqrt(o.object.q[0] * o.object.q[0] + o.object.q[1] * o.object.q[1] +
                                  o.object.q[2] * o.object.q[2] + o.object.q[3] * o.object.q[3]);
      worst_q = std::max(worst_q, std::fabs(qn - 1));
      max_t = std::max(max_t, norm3(o.torque));
    }
    vs_sim_destroy(sim);
    r.ok = clean && worst_q <= 1e-9;
    r.measured = fmt("%s; unit-norm error at most %.1e, largest torque %.3f N m (limit %.1f)",
                     clean ? "clean" : "NOT CLEAN", worst_q, max_t, cfg.limits.max_torque);
    rows.push_back(r);
  }
  // Huge and non-finite device input.
  for (double far : {1e6, 1e300}) {
    Row r{"runtime", fmt("device input %g m away", far),
          "the output within the limits and finite every tick (or zero with the error flag)", "", false};
    const vs_sim_config cfg = base_config();
    const vs_pose start{{0, 0, 0.002}, {1, 0, 0, 0}};
    vs_sim* sim = table_sim(sc, cfg, start);
    vs_body_state hand{};
    hand.q[0] = 1;
    hand.p[0] = far;
    vs_sim_output o{};
    bool ok = true;
    double fmax = 0;
    uint32_t errors = 0;
    for (int k = 0; k < 1000; ++k) {
      vs_sim_tick(sim, &hand, &o);
      ok = ok && finite3(o.force) && finite3(o.torque) &&
           norm3(o.force) <= cfg.limits.max_force * (1 + 1e-12) &&
           norm3(o.torque) <= cfg.limits.max_torque * (1 + 1e-12) && (!o.error || norm3(o.force) == 0);
      fmax = std::max(fmax, norm3(o.force));
      errors += o.error;
    }
    vs_sim_destroy(sim);
    r.ok = ok;
    r.measured = fmt("%s; largest output %.2f N (limit %.0f), %u ticks in the error state",
                     ok ? "clean" : "NOT CLEAN", fmax, cfg.limits.max_force, errors);
    rows.push_back(r);
  }
  {
    Row r{"runtime", "NaN device input",
          "zero output and the error flag at once, held until reset, clean after", "", false};
    const vs_sim_config cfg = base_config();
    const vs_pose start{{0, 0, 0.002}, {1, 0, 0, 0}};
    vs_sim* sim = table_sim(sc, cfg, start);
    vs_body_state hand{};
    hand.q[0] = 1;
    hand.p[2] = 0.01;
    vs_sim_output o{};
    for (int k = 0; k < 100; ++k) vs_sim_tick(sim, &hand, &o);
    const bool pressing = norm3(o.force) > 0 && !o.error;
    hand.v[1] = NAN;
    const vs_status st = vs_sim_tick(sim, &hand, &o);
    const bool zeroed = st != VS_OK && o.error && norm3(o.force) == 0;
    hand.v[1] = 0;
    vs_sim_tick(sim, &hand, &o);
    const bool held = o.error && norm3(o.force) == 0;
    vs_sim_reset(sim, &start);
    vs_sim_tick(sim, &hand, &o);
    const bool recovered = !o.error && finite3(o.force);
    vs_sim_destroy(sim);
    r.ok = pressing && zeroed && held && recovered;
    r.measured = fmt("%s; %s; %s until reset; %s after", pressing ? "pressing before" : "NOT PRESSING",
                     zeroed ? "zero + error at once" : "NOT ZERO", held ? "held" : "NOT HELD",
                     recovered ? "clean" : "NOT CLEAN");
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

int run_bench_stability(const StabilityArgs& a) {
  std::vector<Row> rows = voxmap_cases(a.build_largest);
  for (Row& r : runtime_cases()) rows.push_back(std::move(r));
  size_t failed = 0;
  for (const Row& r : rows) failed += !r.ok;
  if (a.json) {
    nlohmann::json out{{"rows", nlohmann::json::array()}, {"failed", failed}};
    for (const Row& r : rows)
      out["rows"].push_back({{"group", r.group},
                             {"case", r.name},
                             {"expected", r.expected},
                             {"measured", r.measured},
                             {"ok", r.ok}});
    std::printf("%s\n", out.dump(1).c_str());
  } else {
    std::printf("| part | case | expected | measured | |\n|---|---|---|---|---|\n");
    for (const Row& r : rows)
      std::printf("| %s | %s | %s | %s | %s |\n", r.group.c_str(), r.name.c_str(), r.expected.c_str(),
                  r.measured.c_str(), r.ok ? "ok" : "**FAILED**");
  }
  if (a.check && failed) {
    std::fprintf(stderr, "bench stability: %zu of %zu cases missed their expectation\n", failed, rows.size());
    return 1;
  }
  return 0;
}

}  // namespace voxshell::cli

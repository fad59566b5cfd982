// voxshell bench runtime [--points N] [--grid G] [--repeats R] [--json]: nanoseconds per shell point per tick of
// the runtime's contact kernel (voxshell/contact.h), on a synthetic scene built in memory: a G^3 box voxmap and
// an N-point sphere shell sunk wholly inside it, so that every point is read and in contact. Medians of R ticks.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cli/common.h"
#include "formats/pointshell_file.h"
#include "formats/voxmap_file.h"
#include "pointshell/point_shell.h"
#include "voxelizer/voxelize.h"
#include "voxshell/contact.h"

namespace voxshell::cli {
namespace {

TriangleMesh box_mesh(double half) {
  TriangleMesh m;
  for (int c = 0; c < 8; ++c) m.vertices.push_back({c & 1 ? half : -half, c & 2 ? half : -half, c & 4 ? half : -half});
  const uint32_t f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (auto& t : f) m.triangles.push_back({t[0], t[1], t[2]});
  return m;
}

// Octahedron subdivided and projected: a unit sphere.
TriangleMesh sphere_mesh(int level) {
  TriangleMesh m;
  m.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < level; ++l) {
    std::vector<std::array<uint32_t, 3>> next;
    for (const auto& t : m.triangles) {
      uint32_t mid[3];
      for (int e = 0; e < 3; ++e) {
        const Vec3 p = m.vertices[t[e]] + m.vertices[t[(e + 1) % 3]];
        mid[e] = uint32_t(m.vertices.size());
        m.vertices.push_back(p / norm(p));
      }
      next.push_back({t[0], mid[0], mid[2]});
      next.push_back({mid[0], t[1], mid[1]});
      next.push_back({mid[2], mid[1], t[2]});
      next.push_back({mid[0], mid[1], mid[2]});
    }
    m.triangles = std::move(next);
  }
  return m;
}

int run_bench(size_t points, int grid, int repeats, bool json) {
  VoxelizeOptions vo;
  vo.resolution = grid;
  vo.method = VS_METHOD_CHAMFER;
  auto map = voxelize(box_mesh(1.0), vo);
  if (!map.ok()) return fail(map.status());
  const std::string map_bytes = encode_voxmap(map.value(), VS_ENCODING_F32);
  PointShellOptions po;
  po.points = points;
  po.mass = 1;
  auto shell = build_point_shell(sphere_mesh(std::clamp(int(std::log2(double(points)) / 2) - 1, 2, 9)), po);
  if (!shell.ok()) return fail(shell.status());
  // Sunk wholly inside the box: a sphere of radius 0.5 at the centre.
  for (auto& p : shell->points)
    for (float& c : p) c *= 0.5f;
  for (auto& n : shell->nodes) {
    for (float& c : n.centre) c *= 0.5f;
    n.radius *= 0.5f;
  }
  const std::string shell_bytes = encode_pointshell(shell.value());
  vs_voxmap m;
  vs_pointshell s;
  if (vs_voxmap_open(map_bytes.data(), map_bytes.size(), 0, &m) != VS_OK ||
      vs_pointshell_open(shell_bytes.data(), shell_bytes.size(), 0, &s) != VS_OK)
    return fail("bench: could not open the synthetic scene");
  nlohmann::json j;
  j["points"] = s.point_count;
  j["grid"] = {m.dims[0], m.dims[1], m.dims[2]};
  j["threads"] = 1;
  for (vs_depth_mode mode : {VS_DEPTH_NEAREST, VS_DEPTH_TRILINEAR}) {
    const vs_contact_params params{1000, uint32_t(mode), 0};
    const vs_pose pose{{0.01, -0.02, 0.03}, {1, 0, 0, 0}};
    vs_contact_result r{};
    std::vector<double> t;
    for (int k = 0; k < repeats; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      vs_contact_pair(&m, &s, &pose, &params, &r);
      t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(t.begin(), t.end());
    const double med = t[t.size() / 2], p99 = t[std::min(t.size() - 1, size_t(0.99 * double(t.size())))];
    const char* name = mode == VS_DEPTH_NEAREST ? "nearest" : "trilinear";
    j[name] = {{"ns_per_point", med * 1e9 / s.point_count}, {"tick_us_median", med * 1e6}, {"tick_us_p99", p99 * 1e6},
               {"contacts", r.contacts}};
    if (mode == VS_DEPTH_NEAREST) j["ns_per_point"] = med * 1e9 / s.point_count;
  }
  if (json) {
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("runtime contact kernel, one thread: %u points in contact, %ux%ux%u voxmap\n", s.point_count, m.dims[0],
              m.dims[1], m.dims[2]);
  for (const char* name : {"nearest", "trilinear"})
    std::printf("  %-9s %6.2f ns/point  (tick median %.1f us, p99 %.1f us)\n", name, j[name]["ns_per_point"].get<double>(),
                j[name]["tick_us_median"].get<double>(), j[name]["tick_us_p99"].get<double>());
  return 0;
}

}  // namespace

void add_bench(CLI::App& app, Runner& run) {
  struct A {
    std::string what;
    size_t points = 100000;
    int grid = 128, repeats = 200;
    bool json = false;
  };
  auto a = std::make_shared<A>();
  CLI::App* c = app.add_subcommand("bench", "Measure the runtime: ns per point per tick of the contact kernel");
  c->add_option("what", a->what, "What to measure: runtime")->required()->check(CLI::IsMember({"runtime"}));
  c->add_option("--points", a->points, "Points in the shell")->capture_default_str()->check(CLI::Range(size_t(100), size_t(10000000)));
  c->add_option("--grid", a->grid, "Voxels along each side of the voxmap")->capture_default_str()->check(CLI::Range(8, 1024));
  c->add_option("--repeats", a->repeats, "Ticks to time (the median is reported)")->capture_default_str()->check(CLI::Range(1, 100000));
  c->add_flag("--json", a->json, "Machine-readable output");
  c->callback([a, &run] { run = [a] { return run_bench(a->points, a->grid, a->repeats, a->json); }; });
}

}  // namespace voxshell::cli

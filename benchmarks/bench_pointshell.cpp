// Point-shell build time and point count per method and size on shared meshes, with the coverage that the
// build proves and an independent check of it (random surface points against the shell). Medians of --repeats
// runs. Output: a Markdown table.
//
//   bench_pointshell [--meshes a.off,b.off] [--points 10000,30000,100000] [--repeats 3]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/stage_timer.h"
#include "core/stats.h"
#include "core/strings.h"
#include "formats/mesh.h"
#include "pointshell/point_grid.h"
#include "pointshell/point_shell.h"

using namespace voxshell;

namespace {

// Largest distance from n random surface points (uniform by area) to the nearest shell point.
double random_gap(const TriangleMesh& m, const PointShellData& s, size_t n) {
  std::vector<double> cdf;
  double a = 0;
  for (const auto& t : m.triangles) {
    a += 0.5 * norm(cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
    cdf.push_back(a);
  }
  std::vector<Vec3> pts;
  for (const auto& p : s.points) pts.push_back({p[0], p[1], p[2]});
  const PointGrid grid(pts, s.spacing);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0;
  for (size_t i = 0; i < n; ++i) {
    const size_t t =
        std::min(cdf.size() - 1, size_t(std::lower_bound(cdf.begin(), cdf.end(), u(rng) * a) - cdf.begin()));
    double r1 = u(rng), r2 = u(rng);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const auto& f = m.triangles[t];
    const Vec3 q = m.vertices[f[0]] + (m.vertices[f[1]] - m.vertices[f[0]]) * r1 +
                   (m.vertices[f[2]] - m.vertices[f[0]]) * r2;
    worst = std::max(worst, std::sqrt(grid.nearest2_within(q, 2 * s.spacing)));
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> meshes = {"armadillo.off", "fandisk.off"};
  std::vector<size_t> counts = {10000, 30000, 100000};
  int repeats = 3;
  std::string mesh_dir = VOXSHELL_MESH_DIR;
  std::string json_path;  // --json FILE: the rows as JSON too (benchmarks/results/)
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--meshes")
      meshes = split_list(v);
    else if (a == "--points") {
      counts.clear();
      for (const auto& c : split_list(v)) counts.push_back(std::stoul(c));
    } else if (a == "--repeats")
      repeats = std::stoi(v);
    else if (a == "--mesh-dir")
      mesh_dir = v;
    else if (a == "--json")
      json_path = v;
  }
  std::printf(
      "| mesh | triangles | method | points asked | spacing | points (sampled + added) | median s | "
      "k points/s | coverage bound / S | probe gap / S | random gap / S | on-surface error |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& name : meshes) {
    auto mesh = load_mesh(mesh_dir + "/" + name);
    if (!mesh.ok()) {
      std::fprintf(stderr, "%s\n", mesh.status().message().c_str());
      return 1;
    }
    for (vs_sampling method : {VS_SAMPLING_VOXEL, VS_SAMPLING_POISSON})
      for (size_t n : counts) {
        PointShellOptions o;
        o.method = method;
        o.points = n;
        o.mass = 1;
        std::vector<double> t;
        PointShellData s;
        PointShellReport rep;
        for (int r = 0; r < repeats; ++r) {
          rep = {};
          const auto t0 = std::chrono::steady_clock::now();
          auto out = build_point_shell(mesh.value(), o, &rep);
          t.push_back(seconds_since(t0));
          if (!out.ok()) {
            std::fprintf(stderr, "%s\n", out.status().message().c_str());
            return 1;
          }
          s = std::move(out.value());
        }
        const double med = median(t);
        const double gap = random_gap(mesh.value(), s, 200000);
        std::printf(
            "| %s | %zu | %s | %zu | %.4g | %zu (%zu + %zu) | %.3f | %.0f | %.3f | %.3f | %.3f | %.2g |\n",
            name.c_str(), mesh->triangles.size(), sampling_name(method), n, s.spacing, s.points.size(),
            rep.sampled, rep.added, med, double(s.points.size()) / med / 1000, s.coverage / s.spacing,
            rep.probe_gap / s.spacing, gap / s.spacing, s.surface_error);
        rows.push_back({{"mesh", name},
                        {"triangles", mesh->triangles.size()},
                        {"method", sampling_name(method)},
                        {"points_asked", n},
                        {"spacing", s.spacing},
                        {"points", s.points.size()},
                        {"sampled", rep.sampled},
                        {"added", rep.added},
                        {"median_s", med},
                        {"coverage_over_spacing", s.coverage / s.spacing},
                        {"probe_gap_over_spacing", rep.probe_gap / s.spacing},
                        {"random_gap_over_spacing", gap / s.spacing},
                        {"surface_error", s.surface_error}});
        std::fflush(stdout);
      }
  }
  if (!json_path.empty()) std::ofstream(json_path) << nlohmann::json{{"rows", rows}}.dump(1) << "\n";
  return 0;
}

// Voxelize time per method and resolution on shared meshes, against OpenVDB's meshToSignedDistanceField on
// the same mesh and grid (full interior, the same exterior band) in the same run, and each method's error
// against exact distance. Medians of --repeats runs; ratios are measured side by side. Output: a Markdown
// table.
//
//   bench_voxelize [--meshes a.off,b.off] [--resolutions 64,128,256] [--repeats 3] [--band-out 3] [--stages]
//                  [--methods chamfer,chamfer5,edt,openvdb]   (exact always runs: it is the reference)

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "benchmarks/openvdb_reference.h"
#include "core/stage_timer.h"
#include "core/stats.h"
#include "core/strings.h"
#include "formats/mesh.h"
#include "voxelizer/voxelize.h"

using namespace voxshell;

namespace {

template <class F>
double time_once(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return seconds_since(t0);
}

struct ErrorStats {
  double max = 0, mean = 0;
  double wrong_side = 0;  // fraction of interior voxels whose sign is wrong
};

// Errors in voxels over the voxels exact calls interior (inside and not clamped).
ErrorStats compare(const VoxmapData& exact, const GridVector<float>& other) {
  ErrorStats s;
  size_t n = 0, wrong = 0;
  for (size_t v = 0; v < exact.count(); ++v) {
    if (exact.classes[v] != VS_VOXEL_INTERIOR) continue;
    const double e = std::fabs(double(other[v]) - exact.values[v]) / exact.voxel_size;
    s.max = std::max(s.max, e);
    s.mean += e;
    wrong += other[v] <= 0;
    ++n;
  }
  if (n) {
    s.mean /= double(n);
    s.wrong_side = double(wrong) / double(n);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mesh_dir = VOXSHELL_MESH_DIR;
  std::vector<std::string> meshes = {"armadillo.off", "fandisk.off"};
  std::vector<int> resolutions = {64, 128, 256};
  int repeats = 3;
  double band_out = 3;
  bool stages = false;
  std::vector<std::string> methods;  // empty: all, and OpenVDB
  std::string json_path;             // --json FILE: the rows as JSON too (benchmarks/results/)
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--stages") stages = true;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--meshes")
      meshes = split_list(v);
    else if (a == "--resolutions") {
      resolutions.clear();
      for (auto& r : split_list(v)) resolutions.push_back(std::stoi(r));
    } else if (a == "--repeats")
      repeats = std::stoi(v);
    else if (a == "--band-out")
      band_out = std::stod(v);
    else if (a == "--methods")
      methods = split_list(v);
    else if (a == "--mesh-dir")
      mesh_dir = v;
    else if (a == "--json")
      json_path = v;
  }
  std::printf(
      "| mesh | N | grid | method | median s | Mvoxels/s | vs exact | max err (vox) | mean err (vox) | wrong "
      "side |\n");
  std::printf("|---|---:|---|---|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& name : meshes) {
    const std::string path = name.find('/') == std::string::npos ? mesh_dir + "/" + name : name;
    auto mesh = load_mesh(path);
    if (!mesh.ok()) {
      std::fprintf(stderr, "%s\n", mesh.status().message().c_str());
      return 1;
    }
    for (int res : resolutions) {
      VoxelizeOptions opt;
      opt.resolution = res;
      opt.band_out = band_out;
      // Round robin: every repeat runs each method once, so that a slow spell of the machine falls on all of
      // them alike and the ratios stay fair; each time is the median over the repeats.
      std::vector<vs_method> ms = {VS_METHOD_EXACT};
      for (vs_method m : {VS_METHOD_CHAMFER, VS_METHOD_CHAMFER5, VS_METHOD_EDT})
        if (methods.empty() || std::count(methods.begin(), methods.end(), method_name(m))) ms.push_back(m);
      const bool with_vdb = methods.empty() || std::count(methods.begin(), methods.end(), "openvdb");
      std::vector<std::vector<double>> t(ms.size() + 1);
      std::vector<std::pair<vs_method, VoxmapData>> maps(ms.size());
      GridVector<float> vdb_values;
      for (int r = 0; r < repeats; ++r) {
        for (size_t m = 0; m < ms.size(); ++m) {
          opt.method = ms[m];
          VoxmapData out;
          VoxelizeReport rep;
          t[m].push_back(time_once([&] { out = std::move(voxelize(mesh.value(), opt, &rep)).value(); }));
          if (stages && r + 1 == repeats) {
            // Stage times of the last run, to see where a method's time goes (stderr: the table stays clean).
            std::fprintf(stderr, "%s N=%d %s:", name.c_str(), res, method_name(ms[m]));
            for (const auto& [stage, sec] : rep.stage_seconds)
              std::fprintf(stderr, " %s %.3f;", stage.c_str(), sec);
            std::fprintf(stderr, "\n");
          }
          maps[m] = {ms[m], std::move(out)};
        }
        // OpenVDB on the same grid: index (i,j,k) at our voxel center, full interior, the same exterior band
        // (conversion only: the copy into our grid is not timed).
        if (with_vdb) {
          double tv = 0;
          vdb_values = openvdb_signed_distance(mesh.value(), maps[0].second, band_out, &tv);
          t[ms.size()].push_back(tv);
        }
      }
      const VoxmapData& ex = maps[0].second;
      char grid[64];
      std::snprintf(grid, sizeof grid, "%ux%ux%u", ex.dims[0], ex.dims[1], ex.dims[2]);
      const double voxels = double(ex.count());
      const double t_exact = median(t[0]);
      for (size_t m = 0; m < ms.size(); ++m) {
        const double tm = median(t[m]);
        const ErrorStats e = compare(ex, maps[m].second.values);
        std::printf("| %s | %d | %s | %s | %.3f | %.1f | %.2fx | %.4f | %.4f | %.3f%% |\n", name.c_str(), res,
                    grid, method_name(ms[m]), tm, voxels / tm / 1e6, t_exact / tm, e.max, e.mean,
                    100 * e.wrong_side);
        rows.push_back({{"mesh", name},
                        {"resolution", res},
                        {"grid", {ex.dims[0], ex.dims[1], ex.dims[2]}},
                        {"method", method_name(ms[m])},
                        {"median_s", tm},
                        {"mvoxels_per_s", voxels / tm / 1e6},
                        {"speedup_over_exact", t_exact / tm},
                        {"max_error_voxels", e.max},
                        {"mean_error_voxels", e.mean},
                        {"wrong_side_fraction", e.wrong_side}});
      }
      if (!with_vdb) continue;
      const double tv = median(t[ms.size()]);
      const ErrorStats e = compare(ex, vdb_values);
      std::printf(
          "| %s | %d | %s | OpenVDB meshToSignedDistanceField | %.3f | %.1f | %.2fx | %.4f | %.4f | %.3f%% "
          "|\n",
          name.c_str(), res, grid, tv, voxels / tv / 1e6, t_exact / tv, e.max, e.mean, 100 * e.wrong_side);
      rows.push_back({{"mesh", name},
                      {"resolution", res},
                      {"grid", {ex.dims[0], ex.dims[1], ex.dims[2]}},
                      {"method", "openvdb"},
                      {"median_s", tv},
                      {"mvoxels_per_s", voxels / tv / 1e6},
                      {"speedup_over_exact", t_exact / tv},
                      {"max_error_voxels", e.max},
                      {"mean_error_voxels", e.mean},
                      {"wrong_side_fraction", e.wrong_side}});
      std::fflush(stdout);
    }
  }
  if (!json_path.empty()) std::ofstream(json_path) << nlohmann::json{{"rows", rows}}.dump(1) << "\n";
  return 0;
}

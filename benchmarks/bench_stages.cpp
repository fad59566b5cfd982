// The voxelizer's shared stages, each timed alone in a warm loop (medians), where the whole pipeline's noise
// would hide a few milliseconds: scan conversion, the exterior flood fill, the surface voxels' exact
// distances (the seeds of chamfer and edt), and the <3,4,5> chamfer propagation over the solid and its band
// (as voxelize() runs it) on all threads and on one. Checksums of the seeds' distances and of the chamfer
// values show that a change kept the results.
//
//   bench_stages [--meshes a.off,b.off] [--resolution 256] [--repeats 15]

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/stage_timer.h"
#include "core/stats.h"
#include "core/strings.h"
#include "formats/mesh.h"
#include "voxelizer/chamfer_distance.h"
#include "voxelizer/flood_fill.h"
#include "voxelizer/grid.h"
#include "voxelizer/grid_triangles.h"
#include "voxelizer/scan_convert.h"
#include "voxelizer/surface_voxel_distance.h"
#include "voxelizer/voxel_state.h"

using namespace voxshell;

int main(int argc, char** argv) {
  std::vector<std::string> meshes = {"armadillo.off", "fandisk.off"};
  int resolution = 256, repeats = 15;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--meshes")
      meshes = split_list(v);
    else if (a == "--resolution")
      resolution = std::stoi(v);
    else if (a == "--repeats")
      repeats = std::max(1, std::stoi(v));
  }
  std::printf(
      "| mesh | N | grid | surface voxels | scan conversion ms | flood fill ms | surface distances ms | "
      "checksum | "
      "chamfer region voxels | chamfer ms | chamfer 1 thread ms | chamfer checksum |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& name : meshes) {
    const std::string path =
        name.find('/') == std::string::npos ? std::string(VOXSHELL_MESH_DIR) + "/" + name : name;
    auto mesh = load_mesh(path);
    if (!mesh.ok()) {
      std::fprintf(stderr, "%s\n", mesh.status().message().c_str());
      return 1;
    }
    auto grid = make_grid(mesh->bbox_min(), mesh->bbox_max(), 0, resolution, 4);
    if (!grid.ok()) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), grid.status().message().c_str());
      return 1;
    }
    const GridSpec g = grid.value();
    const std::vector<Triangle> tris = grid_triangles(g, mesh->vertices, mesh->triangles);
    Progress progress(nullptr);
    VoxelStates state(g.count());
    std::vector<double> scan, flood, distance;
    std::vector<uint64_t> seeds;
    std::vector<size_t> row_start;
    double checksum = 0;
    for (int r = 0; r < repeats; ++r) {
      std::fill(state.begin(), state.end(), uint8_t(kOpen));
      auto t0 = std::chrono::steady_clock::now();
      if (!scan_convert(g, tris, state, nullptr, progress).ok()) return 1;
      scan.push_back(seconds_since(t0));
      t0 = std::chrono::steady_clock::now();
      flood_fill_exterior(g, state);
      flood.push_back(seconds_since(t0));
      surface_seeds(g, state, seeds, row_start);
      t0 = std::chrono::steady_clock::now();
      const auto hits = surface_voxel_distance(g, tris, nullptr, seeds, row_start, progress);
      distance.push_back(seconds_since(t0));
      checksum = 0;
      for (const auto& h : hits) checksum += h.dist2;
    }
    // The chamfer pass as voxelize() runs it with the default exterior band of 3: seeds at their exact
    // distance, the rest unknown, relaxed in each row's stretch within band + 2 of the solid.
    const auto hits = surface_voxel_distance(g, tris, nullptr, seeds, row_start, progress);
    const std::vector<RowSpan> spans = solid_row_spans(g, state, 3 + 2);
    GridVector<float> values(g.count());
    std::vector<double> chamfer[2];
    double chamfer_sum = 0;
    size_t region = 0;
    for (const RowSpan& s : spans) region += size_t(std::max(0, s.hi - s.lo));
    for (int threads : {0, 1}) {
      tbb::task_arena arena(threads ? threads : tbb::task_arena::automatic);
      for (int r = 0; r < repeats; ++r) {
        std::fill(values.begin(), values.end(), HUGE_VALF);
        for (size_t s = 0; s < seeds.size(); ++s) values[seeds[s]] = float(std::sqrt(hits[s].dist2));
        const auto t0 = std::chrono::steady_clock::now();
        arena.execute([&] { chamfer_propagate(g, values.data(), ChamferMask::kChamfer345, &spans); });
        chamfer[threads].push_back(seconds_since(t0));
      }
      double sum = 0;
      for (size_t row = 0; row < spans.size(); ++row)
        for (int i = spans[row].lo; i < spans[row].hi; ++i) {
          const float v = values[row * g.nx + size_t(i)];
          if (v < HUGE_VALF) sum += v;
        }
      chamfer_sum = sum;
    }
    std::printf("| %s | %d | %ux%ux%u | %zu | %.1f | %.1f | %.1f | %.10g | %zu | %.1f | %.1f | %.6f |\n",
                name.c_str(), resolution, g.nx, g.ny, g.nz, seeds.size(), 1e3 * median(scan),
                1e3 * median(flood), 1e3 * median(distance), checksum, region, 1e3 * median(chamfer[0]),
                1e3 * median(chamfer[1]), chamfer_sum);
  }
  return 0;
}

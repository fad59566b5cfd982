#include "benchmarks/runtime_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "benchmarks/analytic_shapes.h"
#include "core/stats.h"
#include "formats/atomic_file.h"
#include "formats/pointshell_file.h"
#include "formats/voxmap_file.h"
#include "pointshell/point_shell.h"
#include "voxelizer/voxelize.h"
#include "voxshell/voxshell.hpp"

namespace voxshell::bench {
namespace {

// One scene: the voxmap with each layout the kernels are measured over (its own, bricks, an f32 voxmap's
// bricks rounded to int16), and the shell with and without its compact blocks. Each in 2 MiB-aligned memory
// offered as huge pages, as a driver should hold a voxmap of more than a few tens of MB.
struct Scene {
  rt::Voxmap map, bricked, rounded;
  rt::PointShell file_shell, blocks_shell;
  std::string map_bytes, shell_bytes;
};

Status make_scene(size_t points, int grid, vs_encoding encoding, Scene& sc) {
  VoxelizeOptions vo;
  vo.resolution = std::max(8, grid - 8);  // the margin brings the grid to about G
  vo.method = VS_METHOD_CHAMFER;
  ASSIGN_OR_RETURN(const VoxmapData map, voxelize(shapes::make_box({-1, -1, -1}, {1, 1, 1}), vo));
  sc.map_bytes = encode_voxmap(map, encoding);
  PointShellOptions po;
  po.method = VS_SAMPLING_VOXEL;  // fast to build at a million points; the kernel does not care
  po.points = points;
  po.mass = 1;
  const int level = std::clamp(int(std::log2(double(points)) / 2) - 1, 2, 9);
  ASSIGN_OR_RETURN(PointShellData shell, build_point_shell(shapes::make_octasphere(level), po));
  for (auto& p : shell.points)
    for (float& c : p) c *= 0.5f;  // radius 0.5 at the center of the box of half-size 1
  for (auto& n : shell.nodes) {
    for (float& c : n.center) c *= 0.5f;
    n.radius *= 0.5f;
  }
  shell.bbox_min = shell.bbox_min * 0.5;
  shell.bbox_max = shell.bbox_max * 0.5;
  sc.shell_bytes = encode_pointshell(shell);
  for (rt::Voxmap* m : {&sc.map, &sc.bricked, &sc.rounded})
    if (m->open(sc.map_bytes.data(), sc.map_bytes.size(), 0) != VS_OK)
      return Status{Code::kInternal, "the synthetic voxmap does not open"};
  for (rt::PointShell* s : {&sc.file_shell, &sc.blocks_shell})
    if (s->open(sc.shell_bytes.data(), sc.shell_bytes.size(), 0) != VS_OK)
      return Status{Code::kInternal, "the synthetic point shell does not open"};
  if (sc.blocks_shell.attach_blocks() != VS_OK || sc.bricked.attach_bricks(encoding) != VS_OK)
    return Status{Code::kTooLarge, "no memory for the kernel's layouts"};
  if (encoding == VS_ENCODING_F32 && sc.rounded.attach_bricks(VS_ENCODING_I16) != VS_OK)
    return Status{Code::kTooLarge, "no memory for the kernel's layouts"};
  return Status::Ok();
}

Status save_scene(const RuntimeBenchOptions& o, int grid, size_t points, const Scene& sc) {
  // The scene as files, for benchmarks/ab (one build against another on the same bytes).
  const std::string stem = o.save_scene + "/scene_" + std::to_string(grid) + "_" + std::to_string(points) +
                           "_" + (o.encoding == VS_ENCODING_I16 ? "i16" : "f32");
  RETURN_IF_ERROR(write_file_atomic(stem + ".vxm", sc.map_bytes.data(), sc.map_bytes.size()));
  return write_file_atomic(stem + ".vps", sc.shell_bytes.data(), sc.shell_bytes.size());
}

// Median and p99 over `repeats` ticks of one kernel, mode and thread count, the shell first to last and last
// to first in turn as vs_sim does (VS_CONTACT_REVERSE); with more than one thread through the contact pool,
// whose workers spin between ticks as a haptic pool does.
TickTiming time_ticks(const vs_voxmap& map, const vs_pointshell& shell, vs_depth_mode mode, uint32_t kernel,
                      int threads, int repeats, uint32_t* contacts) {
  const vs_contact_params forward{1000, uint32_t(mode), 0, 0, kernel},
      reverse{1000, uint32_t(mode), 0, VS_CONTACT_REVERSE, kernel};
  const vs_pose pose{{0.01, -0.02, 0.03}, {1, 0, 0, 0}};
  std::vector<double> t;
  vs_contact_result total{};
  rt::ContactPool pool;
  if (threads > 1 && pool.create(shell, uint32_t(threads)) != VS_OK) return {};
  const vs_voxmap* maps[1] = {&map};
  for (int k = 0; k < repeats; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const vs_contact_params& params = k & 1 ? reverse : forward;
    if (pool)
      pool.run(maps, &pose, 1, params, total);
    else
      vs_contact_pair(&map, &shell, &pose, &params, &total);
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  *contacts = total.contacts;
  const double med = median(t), p99 = quantile(t, 0.99);
  return {med * 1e9 / shell.point_count, med * 1e6, p99 * 1e6};
}

struct KernelChoice {
  std::string name;
  uint32_t kernel;
  bool blocks, bricks, rounded;
};

KernelChoice choice(const std::string& name) {
  const bool simd = name != "scalar";
  return {name, simd ? uint32_t(VS_KERNEL_SIMD) : uint32_t(VS_KERNEL_SCALAR),
          name.find("blocks") != std::string::npos, name.find("bricks") != std::string::npos,
          name.find("i16") != std::string::npos};
}

bool have_simd() {
  const vs_voxmap map{};
  const vs_pointshell shell{};
  const vs_contact_params params{1, 0, 0, 0, VS_KERNEL_SIMD};
  return vs_contact_kernel_for(&map, &shell, &params) == VS_KERNEL_SIMD;
}

}  // namespace

void set_sweep(RuntimeBenchOptions& o) {
  o.points = {1000, 10000, 100000, 1000000};
  o.grids = {64, 128, 256, 512};
  const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
  o.threads = hw > 1 ? std::vector<int>{1, hw} : std::vector<int>{1};
}

const std::vector<std::string>& runtime_kernels() {
  static const std::vector<std::string> k{
      "scalar", "simd", "simd_blocks", "simd_bricks", "simd_blocks_bricks", "simd_blocks_bricks_i16"};
  return k;
}

StatusOr<std::vector<RuntimeRow>> measure_runtime(const RuntimeBenchOptions& o,
                                                  const std::function<void(const RuntimeRow&)>& on_row) {
  const bool simd = have_simd();
  std::vector<KernelChoice> kernels;
  if (o.kernel == "auto") kernels.push_back(choice(simd ? "simd" : "scalar"));
  for (const std::string& k : runtime_kernels())
    if (o.kernel == "all" || o.kernel == k) kernels.push_back(choice(k));
  if (kernels.empty()) return Status{Code::kInvalidInput, "unknown kernel " + o.kernel, "kernel"};
  const char* encoding = o.encoding == VS_ENCODING_I16 ? "i16" : "f32";
  std::vector<RuntimeRow> rows;
  for (int g : o.grids)
    for (size_t np : o.points) {
      Scene sc;
      RETURN_IF_ERROR(make_scene(np, g, o.encoding, sc));
      if (!o.save_scene.empty()) RETURN_IF_ERROR(save_scene(o, g, np, sc));
      for (int th : o.threads)
        for (const KernelChoice& k : kernels) {
          if (k.kernel == VS_KERNEL_SIMD && !simd) continue;
          if (k.rounded && !sc.rounded.view().bricks) continue;  // an i16 voxmap's bricks are int16 already
          const vs_pointshell& shell = k.blocks ? sc.blocks_shell.view() : sc.file_shell.view();
          const vs_voxmap& vm = k.rounded ? sc.rounded.view() : k.bricks ? sc.bricked.view() : sc.map.view();
          RuntimeRow row;
          row.points = shell.point_count;
          for (int a = 0; a < 3; ++a) row.grid[a] = vm.dims[a];
          row.threads = th;
          row.kernel = k.name;
          row.encoding = encoding;
          row.bricks_error_voxels = vm.bricks ? vm.bricks_error / vm.voxel_size : 0.0;
          uint32_t trilinear_contacts = 0;
          row.nearest = time_ticks(vm, shell, VS_DEPTH_NEAREST, k.kernel, th, o.repeats, &row.contacts);
          row.trilinear =
              time_ticks(vm, shell, VS_DEPTH_TRILINEAR, k.kernel, th, o.repeats, &trilinear_contacts);
          if (on_row) on_row(row);
          rows.push_back(std::move(row));
        }
    }
  return rows;
}

nlohmann::json runtime_row_json(const RuntimeRow& r) {
  auto timing = [](const TickTiming& t) {
    return nlohmann::json{{"ns_per_point", t.ns_per_point},
                          {"tick_us_median", t.tick_us_median},
                          {"tick_us_p99", t.tick_us_p99}};
  };
  return {{"points", r.points},           {"grid", {r.grid[0], r.grid[1], r.grid[2]}},
          {"threads", r.threads},         {"kernel", r.kernel},
          {"encoding", r.encoding},       {"ns_per_point", r.nearest.ns_per_point},
          {"contacts", r.contacts},       {"bricks_error_voxels", r.bricks_error_voxels},
          {"nearest", timing(r.nearest)}, {"trilinear", timing(r.trilinear)}};
}

nlohmann::json runtime_json(const std::vector<RuntimeRow>& rows) {
  nlohmann::json all = nlohmann::json::array();
  for (const RuntimeRow& r : rows) all.push_back(runtime_row_json(r));
  return all.size() == 1 ? all[0] : nlohmann::json{{"rows", all}};
}

std::string runtime_rounding_note(const std::vector<RuntimeRow>& rows) {
  double worst = -1;
  for (const RuntimeRow& r : rows)
    if (r.kernel == "simd_blocks_bricks_i16") worst = std::max(worst, r.bricks_error_voxels);
  if (worst < 0) return {};
  char buf[160];
  std::snprintf(
      buf, sizeof buf,
      "simd_blocks_bricks_i16: the f32 voxmap's values rounded to int16 codes, within %.2g of a voxel\n",
      worst);
  return buf;
}

std::string runtime_table_header() {
  return "| points | grid | threads | kernel | nearest ns/point | nearest tick us | trilinear ns/point | "
         "trilinear tick us |\n|---:|---|---:|---|---:|---:|---:|---:|\n";
}

std::string runtime_table_row(const RuntimeRow& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "| %u | %ux%ux%u | %d | %s | %.2f | %.1f | %.2f | %.1f |\n", r.points,
                r.grid[0], r.grid[1], r.grid[2], r.threads, r.kernel.c_str(), r.nearest.ns_per_point,
                r.nearest.tick_us_median, r.trilinear.ns_per_point, r.trilinear.tick_us_median);
  return buf;
}

}  // namespace voxshell::bench

// voxshell bench runtime [--points N] [--grid G] [--threads T] [--kernel K] [--encoding E] [--repeats R]
// [--sweep]
// [--json]:
// nanoseconds per shell point per tick of the runtime's contact kernels (voxshell/contact.h), side by side,
// on a synthetic scene built in memory: a box voxmap of about G^3 voxels and an N-point sphere shell sunk
// wholly inside it, so that every point is read and in contact. Medians of R ticks; with T threads the
// hierarchy's subtrees are shared out and a tick ends when the last thread is done.
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "cli/bench_accuracy.h"
#include "cli/bench_forces.h"
#include "cli/bench_stability.h"
#include "cli/common.h"
#include "formats/atomic_file.h"
#include "formats/pointshell_file.h"
#include "formats/voxmap_file.h"
#include "pointshell/point_shell.h"
#include "voxelizer/voxelize.h"
#include "voxshell/contact.h"
#include "voxshell/contact_pool.h"

namespace voxshell::cli {
namespace {

TriangleMesh box_mesh(double half) {
  TriangleMesh m;
  for (int c = 0; c < 8; ++c)
    m.vertices.push_back({c & 1 ? half : -half, c & 2 ? half : -half, c & 4 ? half : -half});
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

struct Args {
  std::string what;
  size_t points = 100000;
  int grid = 128, repeats = 200, threads = 1;
  std::string kernel = "auto";
  std::string encoding = "f32";  // runtime: the voxmap's values
  std::string save_scene;        // runtime: also write each scene's voxmap and shell into this folder
  bool json = false, sweep = false, csv = false, check = false, build_largest = false;
  double duration = 10;
  bool repeats_given = false, resolutions_given = false;
  std::vector<std::string> meshes;             // accuracy; forces: the static and the dynamic mesh
  std::string spacings = "0.05,0.025,0.0125";  // forces
  int poses = 200;                             // forces
  std::string resolutions = "32,64,128,256", methods = "exact,edt,chamfer,chamfer5,openvdb";
  std::string sign = "flood";  // accuracy
  size_t samples = 100000;
};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// "32,64,128" into *out (replaced); false, with the error printed, on anything but numbers 8..max.
bool parse_resolutions(const std::string& list, long max, const std::string& what, std::vector<int>* out) {
  out->clear();
  for (const std::string& r : split_list(list)) {
    char* end = nullptr;
    const long v = std::strtol(r.c_str(), &end, 10);
    if (*end || v < 8 || v > max) {
      fail(what + ": --resolutions takes numbers 8.." + std::to_string(max) + ", got \"" + r + "\"", 2);
      return false;
    }
    out->push_back(int(v));
  }
  return true;
}

// One scene: a box voxmap of about G^3 voxels and an N-point sphere shell sunk wholly inside it, so that
// every point is read and in contact.
// A copy in 2 MiB-aligned memory offered to the kernel as transparent huge pages: a large voxmap read at
// random then costs far fewer TLB misses (what a driver should do with a voxmap of more than a few tens of
// MB).
char* huge_alloc(size_t size) {
  const size_t huge = size_t(2) << 20, rounded = (size + huge - 1) / huge * huge;
  char* p = static_cast<char*>(std::aligned_alloc(huge, rounded));
  if (!p) throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
  madvise(p, rounded, MADV_HUGEPAGE);
#endif
  return p;
}
char* huge_copy(const std::string& bytes) {
  char* p = huge_alloc(bytes.size());
  std::memcpy(p, bytes.data(), bytes.size());
  return p;
}

struct BenchScene {
  std::unique_ptr<char, void (*)(void*)> map_bytes{nullptr, &std::free};
  size_t map_size = 0;
  std::string shell_bytes;
  std::vector<unsigned char> blocks;
  vs_voxmap map{}, bricked_map{}, rounded_map{};  // rounded: an f32 voxmap's values in int16 bricks
  std::unique_ptr<char, void (*)(void*)> bricks{nullptr, &std::free}, rounded_bricks{nullptr, &std::free};
  vs_pointshell file_shell{}, blocks_shell{};
};

Status make_scene(size_t points, int grid, vs_encoding encoding, BenchScene& sc) {
  VoxelizeOptions vo;
  vo.resolution = std::max(8, grid - 8);  // the margin brings the grid to about G
  vo.method = VS_METHOD_CHAMFER;
  auto map = voxelize(box_mesh(1.0), vo);
  if (!map.ok()) return map.status();
  {
    const std::string bytes = encode_voxmap(map.value(), encoding);
    sc.map_bytes = std::unique_ptr<char, void (*)(void*)>(huge_copy(bytes), &std::free);
    sc.map_size = bytes.size();
  }
  PointShellOptions po;
  po.method = VS_SAMPLING_VOXEL;  // fast to build at a million points; the kernel does not care
  po.points = points;
  po.mass = 1;
  auto shell = build_point_shell(sphere_mesh(std::clamp(int(std::log2(double(points)) / 2) - 1, 2, 9)), po);
  if (!shell.ok()) return shell.status();
  for (auto& p : shell->points)
    for (float& c : p) c *= 0.5f;  // radius 0.5 at the centre of the box of half-size 1
  for (auto& n : shell->nodes) {
    for (float& c : n.centre) c *= 0.5f;
    n.radius *= 0.5f;
  }
  shell->bbox_min = shell->bbox_min * 0.5;
  shell->bbox_max = shell->bbox_max * 0.5;
  sc.shell_bytes = encode_pointshell(shell.value());
  if (vs_voxmap_open(sc.map_bytes.get(), sc.map_size, 0, &sc.map) != VS_OK ||
      vs_pointshell_open(sc.shell_bytes.data(), sc.shell_bytes.size(), 0, &sc.file_shell) != VS_OK)
    return Status{Code::kInvalidInput, "bench: could not open the synthetic scene"};
  sc.blocks_shell = sc.file_shell;
  sc.blocks.resize(vs_pointshell_blocks_size(&sc.blocks_shell));
  vs_pointshell_attach_blocks(&sc.blocks_shell, sc.blocks.data(), sc.blocks.size());
  sc.bricked_map = sc.map;
  const size_t bricks_size = vs_voxmap_bricks_size(&sc.map);
  sc.bricks.reset(huge_alloc(bricks_size));
  vs_voxmap_attach_bricks(&sc.bricked_map, sc.bricks.get(), bricks_size);
  if (encoding == VS_ENCODING_F32) {
    sc.rounded_map = sc.map;
    const size_t rounded_size = vs_voxmap_bricks_size_as(&sc.map, VS_ENCODING_I16);
    sc.rounded_bricks.reset(huge_alloc(rounded_size));
    vs_voxmap_attach_bricks_as(&sc.rounded_map, VS_ENCODING_I16, sc.rounded_bricks.get(), rounded_size);
  }
  return Status{};
}

struct Timing {
  double ns_per_point, tick_us_median, tick_us_p99;
  uint32_t contacts;
};

// Median over `repeats` ticks of one kernel, mode and thread count: with more than one thread, through the
// runtime's contact pool (the sim's), whose workers spin between ticks as a haptic pool does.
Timing time_ticks(const vs_voxmap& map, const vs_pointshell& shell, vs_depth_mode mode, int threads,
                  int repeats) {
  // The shell first to last and last to first in turn, as vs_sim does (VS_CONTACT_REVERSE).
  const vs_contact_params forward{1000, uint32_t(mode), 0, 0},
      reverse{1000, uint32_t(mode), 0, VS_CONTACT_REVERSE};
  const vs_pose pose{{0.01, -0.02, 0.03}, {1, 0, 0, 0}};
  std::vector<double> t;
  vs_contact_result total{};
  vs_contact_pool* pool = nullptr;
  if (threads > 1 && vs_contact_pool_create(&shell, uint32_t(threads), &pool) != VS_OK) return {0, 0, 0, 0};
  const vs_voxmap* maps[1] = {&map};
  for (int k = 0; k < repeats; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const vs_contact_params& params = k & 1 ? reverse : forward;
    if (pool)
      vs_contact_pool_run(pool, maps, &pose, 1, &params, &total);
    else
      vs_contact_pair(&map, &shell, &pose, &params, &total);
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  vs_contact_pool_destroy(pool);
  std::sort(t.begin(), t.end());
  const double med = t[t.size() / 2], p99 = t[std::min(t.size() - 1, size_t(0.99 * double(t.size())))];
  return {med * 1e9 / shell.point_count, med * 1e6, p99 * 1e6, total.contacts};
}

struct KernelChoice {
  const char* name;
  uint32_t kernel;
  bool blocks, bricks,
      rounded = false;  // rounded: int16 bricks of an f32 voxmap (vs_voxmap_attach_bricks_as)
};

// How long this machine holds a spinning thread off the CPU: the largest gap between two readings of the
// clock in a busy loop, and how many gaps pass 100 us and 1 ms. A haptic loop can do no better than this.
// The machine's steal time so far (/proc/stat: time the hypervisor ran something else on our virtual CPUs),
// in ms; -1 where the kernel does not say.
double steal_ms() {
  std::FILE* f = std::fopen("/proc/stat", "r");
  if (!f) return -1;
  unsigned long long v[8] = {};
  const int n = std::fscanf(f, "cpu %llu %llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3],
                            &v[4], &v[5], &v[6], &v[7]);
  std::fclose(f);
  const long hz = sysconf(_SC_CLK_TCK);
  return n == 8 && hz > 0 ? double(v[7]) * 1e3 / double(hz) : -1;
}

// Involuntary context switches of the calling thread: how often this (guest) kernel preempted it.
long preemptions() {
  rusage u{};
  return getrusage(RUSAGE_THREAD, &u) == 0 ? u.ru_nivcsw : -1;
}

int run_stalls(const Args& a) {
  using clock = std::chrono::steady_clock;
  const double steal0 = steal_ms();
  const long preempted0 = preemptions();
  const clock::time_point t0 = clock::now();
  const clock::time_point end =
      t0 + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(a.duration));
  auto last = t0;
  double max_gap = 0;
  uint64_t over_100us = 0, over_1ms = 0, readings = 0;
  double stalled = 0;  // the gaps over 100 us, summed
  for (auto t = clock::now(); t < end; t = clock::now(), ++readings) {
    const double g = std::chrono::duration<double>(t - last).count();
    max_gap = std::max(max_gap, g);
    over_100us += g > 100e-6;
    over_1ms += g > 1e-3;
    stalled += g > 100e-6 ? g : 0;
    last = t;
  }
  // Whose stalls they were: this kernel's preemptions of the thread, and the hypervisor's steal time (all
  // virtual CPUs) over the same span.
  const double steal1 = steal_ms();
  const long preempted1 = preemptions();
  nlohmann::json j{{"duration_s", a.duration},
                   {"max_gap_us", max_gap * 1e6},
                   {"gaps_over_100us", over_100us},
                   {"gaps_over_1ms", over_1ms},
                   {"stalled_ms", stalled * 1e3},
                   {"steal_ms", steal0 >= 0 && steal1 >= 0 ? steal1 - steal0 : -1.0},
                   {"preemptions", preempted0 >= 0 && preempted1 >= 0 ? preempted1 - preempted0 : -1L},
                   {"readings", readings}};
  if (a.json)
    std::printf("%s\n", j.dump(2).c_str());
  else
    std::printf(
        "a spinning thread for %.1f s: largest stall %.1f us, %llu stalls over 100 us, %llu over 1 ms, %.1f "
        "ms "
        "stalled; steal time %.1f ms, %ld preemptions\n",
        a.duration, max_gap * 1e6, (unsigned long long)over_100us, (unsigned long long)over_1ms,
        stalled * 1e3, j["steal_ms"].get<double>(), j["preemptions"].get<long>());
  return 0;
}

int run_bench(const Args& a) {
  if (a.what == "stalls") return run_stalls(a);
  if (a.what == "stability") {
    StabilityArgs st;
    st.json = a.json;
    st.check = a.check;
    st.build_largest = a.build_largest;
    return run_bench_stability(st);
  }
  if (a.what == "forces") {
    if (a.meshes.size() != 2) return fail("bench forces: give the static mesh and the dynamic mesh", 2);
    ForcesArgs fa;
    fa.static_mesh = a.meshes[0], fa.dynamic_mesh = a.meshes[1];
    if (a.resolutions_given && !parse_resolutions(a.resolutions, 1024, "bench forces", &fa.resolutions))
      return 2;
    fa.spacings.clear();
    for (const std::string& r : split_list(a.spacings)) {
      char* end = nullptr;
      const double v = std::strtod(r.c_str(), &end);
      if (*end || !(v >= 0.002 && v <= 0.5))
        return fail(
            "bench forces: --spacings takes fractions 0.002..0.5 of the object's diagonal, got \"" + r + "\"",
            2);
      fa.spacings.push_back(v);
    }
    if (fa.spacings.empty() || fa.resolutions.empty()) return fail("bench forces: empty list", 2);
    fa.poses = a.poses;
    fa.json = a.json;
    return run_bench_forces(fa);
  }
  if (a.what == "accuracy") {
    if (a.meshes.empty()) return fail("bench accuracy: give one or more meshes", 2);
    AccuracyArgs acc;
    acc.meshes = a.meshes;
    if (!parse_resolutions(a.resolutions, 2048, "bench accuracy", &acc.resolutions)) return 2;
    acc.methods = split_list(a.methods);
    acc.repeats = a.repeats_given ? a.repeats : 3;
    acc.samples = a.samples;
    acc.json = a.json, acc.csv = a.csv, acc.check = a.check;
    acc.winding = a.sign == "winding";
    return run_bench_accuracy(acc);
  }
  std::vector<KernelChoice> kernels;
  const bool have_simd = vs_contact_set_kernel(VS_KERNEL_SIMD) == VS_KERNEL_SIMD;
  vs_contact_set_kernel(VS_KERNEL_AUTO);
  // auto: what vs_contact_pair() does by default (the widest kernel, the file's layout).
  if (a.kernel == "auto")
    kernels.push_back(have_simd ? KernelChoice{"simd", VS_KERNEL_SIMD, false, false}
                                : KernelChoice{"scalar", VS_KERNEL_SCALAR, false, false});
  for (const KernelChoice& k : {KernelChoice{"scalar", VS_KERNEL_SCALAR, false, false},
                                KernelChoice{"simd", VS_KERNEL_SIMD, false, false},
                                KernelChoice{"simd_blocks", VS_KERNEL_SIMD, true, false},
                                KernelChoice{"simd_bricks", VS_KERNEL_SIMD, false, true},
                                KernelChoice{"simd_blocks_bricks", VS_KERNEL_SIMD, true, true},
                                KernelChoice{"simd_blocks_bricks_i16", VS_KERNEL_SIMD, true, true, true}})
    if (a.kernel == "all" || a.kernel == k.name) kernels.push_back(k);
  std::vector<size_t> point_counts{a.points};
  std::vector<int> grids{a.grid}, thread_counts{a.threads};
  if (a.sweep) {
    point_counts = {1000, 10000, 100000, 1000000};
    grids = {64, 128, 256, 512};
    const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
    thread_counts = hw > 1 ? std::vector<int>{1, hw} : std::vector<int>{1};
  }
  nlohmann::json rows = nlohmann::json::array();
  if (!a.json)
    std::printf(
        "| points | grid | threads | kernel | nearest ns/point | nearest tick us | trilinear ns/point | "
        "trilinear tick us |\n"
        "|---:|---|---:|---|---:|---:|---:|---:|\n");
  for (int g : grids) {
    for (size_t np : point_counts) {
      BenchScene sc;
      const vs_encoding enc = a.encoding == "i16" ? VS_ENCODING_I16 : VS_ENCODING_F32;
      if (Status st = make_scene(np, g, enc, sc); !st.ok()) return fail(st);
      if (!a.save_scene.empty()) {
        // The scene as files, for benchmarks/ab (one build against another on the same bytes).
        const std::string stem =
            a.save_scene + "/scene_" + std::to_string(g) + "_" + std::to_string(np) + "_" + a.encoding;
        if (Status st = write_file_atomic(stem + ".vxm", sc.map_bytes.get(), sc.map_size); !st.ok())
          return fail(st);
        if (Status st = write_file_atomic(stem + ".vps", sc.shell_bytes.data(), sc.shell_bytes.size());
            !st.ok())
          return fail(st);
      }
      for (int th : thread_counts) {
        for (const KernelChoice& k : kernels) {
          if (k.kernel == VS_KERNEL_SIMD && !have_simd) continue;
          if (k.rounded && !sc.rounded_map.bricks) continue;  // an i16 voxmap's bricks are int16 already
          vs_contact_set_kernel(k.kernel);
          const vs_pointshell& shell = k.blocks ? sc.blocks_shell : sc.file_shell;
          const vs_voxmap& vm = k.rounded ? sc.rounded_map : k.bricks ? sc.bricked_map : sc.map;
          const Timing tn = time_ticks(vm, shell, VS_DEPTH_NEAREST, th, a.repeats);
          const Timing tt = time_ticks(vm, shell, VS_DEPTH_TRILINEAR, th, a.repeats);
          vs_contact_set_kernel(VS_KERNEL_AUTO);
          nlohmann::json row{{"points", sc.file_shell.point_count},
                             {"grid", {sc.map.dims[0], sc.map.dims[1], sc.map.dims[2]}},
                             {"threads", th},
                             {"kernel", k.name},
                             {"encoding", a.encoding},
                             {"ns_per_point", tn.ns_per_point},
                             {"contacts", tn.contacts},
                             {"bricks_error_voxels", vm.bricks ? vm.bricks_error / vm.voxel_size : 0.0},
                             {"nearest",
                              {{"ns_per_point", tn.ns_per_point},
                               {"tick_us_median", tn.tick_us_median},
                               {"tick_us_p99", tn.tick_us_p99}}},
                             {"trilinear",
                              {{"ns_per_point", tt.ns_per_point},
                               {"tick_us_median", tt.tick_us_median},
                               {"tick_us_p99", tt.tick_us_p99}}}};
          rows.push_back(row);
          if (!a.json) {
            std::printf("| %u | %ux%ux%u | %d | %s | %.2f | %.1f | %.2f | %.1f |\n",
                        sc.file_shell.point_count, sc.map.dims[0], sc.map.dims[1], sc.map.dims[2], th, k.name,
                        tn.ns_per_point, tn.tick_us_median, tt.ns_per_point, tt.tick_us_median);
            std::fflush(stdout);
          }
        }
      }
    }
  }
  if (!a.json) {
    double worst = -1;  // the int16 bricks' rounding, when measured
    for (const auto& r : rows)
      if (r["kernel"] == "simd_blocks_bricks_i16")
        worst = std::max(worst, r["bricks_error_voxels"].get<double>());
    if (worst >= 0)
      std::printf(
          "\nsimd_blocks_bricks_i16: the f32 voxmap's values rounded to int16 codes, within %.2g of a "
          "voxel\n",
          worst);
  }
  if (a.json) {
    // One row: its fields at the top level (ns_per_point is the nearest mode's); several: {"rows": [...]}.
    nlohmann::json out = rows.size() == 1 ? rows[0] : nlohmann::json{{"rows", rows}};
    std::printf("%s\n", out.dump(2).c_str());
  }
  return 0;
}

}  // namespace

void add_bench(CLI::App& app, Runner& run) {
  auto a = std::make_shared<Args>();
  CLI::App* c =
      app.add_subcommand("bench", "Measure the runtime: ns per point per tick of the contact kernel");
  c->add_option(
       "what", a->what,
       "What to measure: runtime (the contact kernels), stalls (the machine's own), accuracy (each "
       "distance method against exact distance), stability (the numerical extremes, each case checked) or "
       "forces (VPS forces against exact depths, and their continuity)")
      ->required()
      ->check(CLI::IsMember({"runtime", "stalls", "accuracy", "stability", "forces"}));
  c->add_option("meshes", a->meshes, "accuracy: the meshes; forces: the static mesh, then the dynamic one");
  c->add_option("--spacings", a->spacings, "forces: shell spacings, fractions of the dynamic mesh's diagonal")
      ->capture_default_str();
  c->add_option("--poses", a->poses, "forces: random contact poses")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  c->add_option("--resolutions", a->resolutions, "accuracy: grid resolutions")->capture_default_str();
  c->add_option("--methods", a->methods, "accuracy: methods (exact, edt, chamfer, chamfer5, openvdb)")
      ->capture_default_str();
  c->add_option("--samples", a->samples, "accuracy: random voxel centres and points per grid")
      ->capture_default_str()
      ->check(CLI::Range(size_t(100), size_t(100000000)));
  c->add_flag("--csv", a->csv, "accuracy: CSV output");
  c->add_option("--sign", a->sign,
                "accuracy: inside/outside of our methods, flood or winding (for open meshes)")
      ->capture_default_str()
      ->check(CLI::IsMember({"flood", "winding"}));
  c->add_flag("--check", a->check,
              "accuracy: exit 1 if a method leaves its stated error envelope; stability: if a case misses "
              "its expectation");
  c->add_flag(
      "--build-largest", a->build_largest,
      "stability: build the largest grid that fits in memory (minutes, most of the machine's memory)");
  c->add_option("--duration", a->duration, "stalls: seconds to watch")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 3600.0));
  c->add_option("--points", a->points, "Points in the shell")
      ->capture_default_str()
      ->check(CLI::Range(size_t(100), size_t(10000000)));
  c->add_option("--grid", a->grid, "Voxels along each side of the voxmap")
      ->capture_default_str()
      ->check(CLI::Range(16, 1024));
  c->add_option("--threads", a->threads, "Threads sharing each tick's subtrees")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  c->add_option("--encoding", a->encoding, "The voxmap's values: f32, or i16 (half the bytes, 4x4x2 bricks)")
      ->capture_default_str()
      ->check(CLI::IsMember({"f32", "i16"}));
  c->add_option("--kernel", a->kernel,
                "auto (the default kernel), scalar, simd (the file's layouts), simd_blocks (the shell's "
                "compact blocks), simd_bricks (the voxmap's bricks), simd_blocks_bricks (both), "
                "simd_blocks_bricks_i16 (both, an f32 voxmap's bricks rounded to int16) or all")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "all", "scalar", "simd", "simd_blocks", "simd_bricks",
                             "simd_blocks_bricks", "simd_blocks_bricks_i16"}));
  c->add_option("--repeats", a->repeats, "Ticks to time (the median is reported)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  c->add_flag("--sweep", a->sweep, "1k to 1M points against 64^3 to 512^3 grids, one thread and all threads");
  c->add_option("--save-scene", a->save_scene,
                "runtime: also write each scene as DIR/scene_G_N_E.vxm and .vps (for benchmarks/ab)");
  c->add_flag("--json", a->json, "Machine-readable output");
  c->callback([a, c, &run] {
    a->repeats_given = c->count("--repeats") > 0;
    a->resolutions_given = c->count("--resolutions") > 0;
    run = [a] { return run_bench(*a); };
  });
}

}  // namespace voxshell::cli

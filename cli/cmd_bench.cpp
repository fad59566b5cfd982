// voxshell bench runtime|stalls|accuracy|forces: thin subcommands over the benchmark harnesses
// (benchmarks/*_bench.h), each with only its own options.
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <thread>

#include "benchmarks/accuracy_bench.h"
#include "benchmarks/forces_bench.h"
#include "benchmarks/runtime_bench.h"
#include "benchmarks/stalls_bench.h"
#include "cli/common.h"
#include "core/strings.h"

namespace voxshell::cli {
namespace {

struct RuntimeArgs {
  bench::RuntimeBenchOptions o;
  size_t points = 100000;
  int grid = 128, threads = 1;
  std::string encoding = "f32";
  bool sweep = false, json = false;
};

int run_runtime(const RuntimeArgs& a) {
  bench::RuntimeBenchOptions o = a.o;
  o.points = {a.points};
  o.grids = {a.grid};
  o.threads = {a.threads};
  o.encoding = a.encoding == "i16" ? VS_ENCODING_I16 : VS_ENCODING_F32;
  if (a.sweep) bench::set_sweep(o);
  if (!a.json) std::printf("%s", bench::runtime_table_header().c_str());
  auto rows = bench::measure_runtime(o, [&](const bench::RuntimeRow& r) {
    if (a.json) return;
    std::printf("%s", bench::runtime_table_row(r).c_str());
    std::fflush(stdout);
  });
  if (!rows.ok()) return fail(rows.status());
  if (a.json) {
    // One row: its fields at the top level (ns_per_point is the nearest mode's); several: {"rows": [...]}.
    nlohmann::json all = nlohmann::json::array();
    for (const bench::RuntimeRow& r : *rows) all.push_back(bench::runtime_row_json(r));
    std::printf("%s\n", (all.size() == 1 ? all[0] : nlohmann::json{{"rows", all}}).dump(2).c_str());
    return 0;
  }
  double worst = -1;  // the int16 bricks' rounding, when measured
  for (const bench::RuntimeRow& r : *rows)
    if (r.kernel == "simd_blocks_bricks_i16") worst = std::max(worst, r.bricks_error_voxels);
  if (worst >= 0)
    std::printf(
        "\nsimd_blocks_bricks_i16: the f32 voxmap's values rounded to int16 codes, within %.2g of a voxel\n",
        worst);
  return 0;
}

void add_runtime(CLI::App& bench, Runner& run) {
  auto a = std::make_shared<RuntimeArgs>();
  CLI::App* c =
      bench.add_subcommand("runtime", "ns per shell point per tick of the runtime's contact kernels");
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
  std::vector<std::string> kernels{"auto", "all"};
  for (const std::string& k : bench::runtime_kernels()) kernels.push_back(k);
  c->add_option("--kernel", a->o.kernel,
                "auto (the default kernel), scalar, simd (the file's layouts), simd_blocks (the shell's "
                "compact blocks), simd_bricks (the voxmap's bricks), simd_blocks_bricks (both), "
                "simd_blocks_bricks_i16 (both, an f32 voxmap's bricks rounded to int16) or all")
      ->capture_default_str()
      ->check(CLI::IsMember(kernels));
  c->add_option("--repeats", a->o.repeats, "Ticks to time (the median is reported)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  c->add_flag("--sweep", a->sweep, "1k to 1M points against 64^3 to 512^3 grids, one thread and all threads");
  c->add_option("--save-scene", a->o.save_scene,
                "Also write each scene as DIR/scene_G_N_E.vxm and .vps (benchmarks/ab)");
  c->add_flag("--json", a->json, "Machine-readable output");
  c->callback([a, &run] { run = [a] { return run_runtime(*a); }; });
}

void add_stalls(CLI::App& bench, Runner& run) {
  auto duration = std::make_shared<double>(10);
  auto json = std::make_shared<bool>(false);
  CLI::App* c = bench.add_subcommand("stalls", "How long this machine holds a spinning thread off the CPU");
  c->add_option("--duration", *duration, "Seconds to watch")
      ->capture_default_str()
      ->check(finite_range(0.01, 3600.0));
  c->add_flag("--json", *json, "Machine-readable output");
  c->callback([duration, json, &run] {
    run = [duration, json] {
      const bench::StallReport r = bench::measure_stalls(*duration);
      std::printf("%s",
                  *json ? (bench::stall_json(r).dump(2) + "\n").c_str() : bench::stall_summary(r).c_str());
      return 0;
    };
  });
}

struct AccuracyArgs {
  bench::AccuracyOptions o;
  std::string resolutions = "32,64,128,256", methods = "exact,edt,chamfer,chamfer5,openvdb", sign = "flood";
  bool json = false, csv = false, check = false;
};

int run_accuracy(const AccuracyArgs& a) {
  bench::AccuracyOptions o = a.o;
  auto resolutions = bench::parse_resolutions(a.resolutions, 2048);
  if (!resolutions.ok()) return fail(resolutions.status().prefixed("bench accuracy"));
  o.resolutions = *resolutions;
  o.methods = split_list(a.methods);
  o.winding = a.sign == "winding";
  const bool table = !a.json && !a.csv;
  bool first = true;
  auto rows = bench::measure_accuracy(
      o,
      [&](const bench::AccuracyRow& r) {
        if (!table) return;
        std::printf("%s%s", first ? bench::accuracy_table_header().c_str() : "",
                    bench::accuracy_table_row(r).c_str());
        std::fflush(stdout);
        first = false;
      },
      [&](const std::string& note) {
        if (table) std::fprintf(stderr, "bench accuracy: %s\n", note.c_str());
      });
  if (!rows.ok()) return fail(rows.status());
  const std::vector<std::string> violations = bench::accuracy_violations(*rows);
  if (a.check)
    for (const std::string& v : violations) std::fprintf(stderr, "bench accuracy: %s\n", v.c_str());
  if (a.json) std::printf("%s\n", bench::accuracy_json(*rows).dump(2).c_str());
  if (a.csv) std::printf("%s", bench::accuracy_csv(*rows).c_str());
  return a.check && !violations.empty() ? 1 : 0;
}

void add_accuracy(CLI::App& bench, Runner& run) {
  auto a = std::make_shared<AccuracyArgs>();
  CLI::App* c = bench.add_subcommand("accuracy",
                                     "Each distance method's time, memory and error against exact distance");
  c->add_option("meshes", a->o.meshes, "The meshes")->required();
  c->add_option("--resolutions", a->resolutions, "Grid resolutions")->capture_default_str();
  c->add_option("--methods", a->methods, "Methods (exact, edt, chamfer, chamfer5, openvdb)")
      ->capture_default_str();
  c->add_option("--samples", a->o.samples, "Random voxel centers and points per grid")
      ->capture_default_str()
      ->check(CLI::Range(size_t(100), size_t(100000000)));
  c->add_option("--repeats", a->o.repeats, "Builds to time (the median is reported)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  c->add_option("--sign", a->sign, "Inside/outside of our methods, flood or winding (for open meshes)")
      ->capture_default_str()
      ->check(CLI::IsMember({"flood", "winding"}));
  auto* csv = c->add_flag("--csv", a->csv, "CSV output");
  c->add_flag("--json", a->json, "Machine-readable output")->excludes(csv);
  c->add_flag("--check", a->check, "Exit 1 if a method leaves its stated error envelope");
  c->callback([a, &run] { run = [a] { return run_accuracy(*a); }; });
}

struct ForcesArgs {
  bench::ForcesOptions o;
  std::string resolutions = "32,64,128", spacings = "0.05,0.025,0.0125";
  bool json = false;
};

int run_forces(const ForcesArgs& a) {
  bench::ForcesOptions o = a.o;
  auto resolutions = bench::parse_resolutions(a.resolutions, 1024);
  if (!resolutions.ok()) return fail(resolutions.status().prefixed("bench forces"));
  o.resolutions = *resolutions;
  o.spacings.clear();
  for (const std::string& r : split_list(a.spacings)) {
    char* end = nullptr;
    const double v = std::strtod(r.c_str(), &end);
    if (*end || !(v >= 0.002 && v <= 0.5))
      return fail(
          "bench forces: --spacings takes fractions 0.002..0.5 of the object's diagonal, got \"" + r + "\"",
          2);
    o.spacings.push_back(v);
  }
  if (o.spacings.empty()) return fail("bench forces: --spacings is empty", 2);
  if (!a.json) std::printf("%s", bench::forces_table_header().c_str());
  auto rows = bench::measure_forces(o, [&](const nlohmann::json& r) {
    if (!a.json) std::printf("%s", bench::forces_table_row(r).c_str());
  });
  if (!rows.ok()) return fail(rows.status().prefixed("bench forces"));
  if (a.json) std::printf("%s\n", nlohmann::json{{"rows", *rows}}.dump(1).c_str());
  return 0;
}

void add_forces(CLI::App& bench, Runner& run) {
  auto a = std::make_shared<ForcesArgs>();
  CLI::App* c = bench.add_subcommand("forces", "VPS forces against exact depths, and their continuity");
  c->add_option("static", a->o.static_mesh, "The static mesh (voxelized)")->required();
  c->add_option("dynamic", a->o.dynamic_mesh, "The dynamic mesh (sampled into point shells)")->required();
  c->add_option("--resolutions", a->resolutions, "Grid resolutions of the static mesh")
      ->capture_default_str();
  c->add_option("--spacings", a->spacings, "Shell spacings, fractions of the dynamic mesh's diagonal")
      ->capture_default_str();
  c->add_option("--poses", a->o.poses, "Random contact poses")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  c->add_flag("--json", a->json, "Machine-readable output");
  c->callback([a, &run] { run = [a] { return run_forces(*a); }; });
}

}  // namespace

void add_bench(CLI::App& app, Runner& run) {
  CLI::App* c = app.add_subcommand("bench",
                                   "Measure: the runtime's kernels, the machine's stalls, the methods' "
                                   "accuracy, the forces' accuracy");
  c->require_subcommand(1);
  add_runtime(*c, run);
  add_stalls(*c, run);
  add_accuracy(*c, run);
  add_forces(*c, run);
}

}  // namespace voxshell::cli

// voxshell voxelize MESH -o OUT.vxm: the voxmap pipeline (voxelizer/voxelize.h).
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/common.h"
#include "formats/mesh.h"
#include "formats/voxmap_file.h"
#include "voxelizer/voxelize.h"
#include "voxshell/vxm_layout.h"

namespace voxshell::cli {
namespace {

struct Args {
  std::string mesh, out, method = "exact", sign = "flood", encoding = "f32", union_mode = "auto";
  double voxel_size = 0, band_in = -1, band_out = 3;
  int resolution = 0, threads = 0;
  bool quiet = false, verbose = false;
  MeshReadOptions read;
};

int run_voxelize(const Args& a) {
  VoxelizeOptions opt;
  opt.voxel_size = a.voxel_size;
  opt.resolution = a.resolution;
  if (!parse_method(a.method, &opt.method)) return fail("unknown --method '" + a.method + "'", 2);
  opt.band_in = a.band_in;
  opt.band_out = a.band_out;
  opt.sign = a.sign == "winding" ? SignMode::kWinding : SignMode::kFlood;
  opt.union_mode =
      a.union_mode == "on" ? UnionMode::kOn : (a.union_mode == "off" ? UnionMode::kOff : UnionMode::kAuto);
  opt.progress = a.quiet ? nullptr : terminal_progress();
  const auto threads = limit_threads(a.threads);
  if (int rc = check_output(a.out, {a.mesh}, "--output")) return rc;

  auto mesh = load_mesh(a.mesh, a.read);
  if (!mesh.ok()) return fail(mesh.status());
  VoxelizeReport report;
  auto map = voxelize(mesh.value(), opt, &report);
  if (!map.ok()) return fail(map.status().prefixed(a.mesh));
  print_warnings(a.mesh, report.warnings);
  const vs_encoding enc = a.encoding == "i16" ? VS_ENCODING_I16 : VS_ENCODING_F32;
  if (Status s = write_voxmap(map.value(), enc, a.out); !s.ok()) return fail(s);
  if (!a.quiet) {
    const auto& m = map.value();
    std::printf("%s: %ux%ux%u voxels of %.6g, method %s, %s; exterior %llu, surface %llu, interior %llu%s\n",
                a.out.c_str(), m.dims[0], m.dims[1], m.dims[2], m.voxel_size, method_name(m.method),
                a.encoding.c_str(), (unsigned long long)report.counts[0],
                (unsigned long long)report.counts[1], (unsigned long long)report.counts[2],
                report.union_used ? " (union of overlapping parts)" : "");
  }
  if (a.verbose) {
    char estimate[64];
    std::snprintf(estimate, sizeof estimate, " (memory estimate %.1f MiB)",
                  double(report.memory_estimate) / (1 << 20));
    print_stage_seconds(report.stage_seconds, estimate);
    if (report.leak_samples)
      std::fprintf(stderr, "  leak check: %llu of %llu sampled voxels disagree with the winding number\n",
                   (unsigned long long)report.leak_mismatches, (unsigned long long)report.leak_samples);
    if (report.leak_check_skipped)
      std::fprintf(
          stderr,
          "  leak check: not needed, the surface is closed (every edge has an even number of faces)\n");
    if (report.union_used)
      std::fprintf(stderr,
                   "  union: %llu buried surface voxels, %llu contested triangles, %llu fragments%s\n",
                   (unsigned long long)report.buried_surface_voxels,
                   (unsigned long long)report.contested_triangles, (unsigned long long)report.union_fragments,
                   report.union_pseudonormal_signs ? "; surface voxels signed by pseudonormals" : "");
  }
  return 0;
}

}  // namespace

void add_voxelize(CLI::App& app, Runner& run) {
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("voxelize", "Turn a static mesh into a voxmap of signed distances (.vxm)");
  c->add_option("mesh", a->mesh, "Input mesh (.obj .stl .ply .off .gltf .glb)")->required();
  c->add_option("-o,--output", a->out, "Output voxmap (.vxm)")->required();
  auto* vs = c->add_option("--voxel-size", a->voxel_size, "Voxel edge length, mesh units")
                 ->check(finite_range(VS_VXM_MIN_VOXEL_SIZE, VS_VXM_MAX_VOXEL_SIZE));
  auto* res =
      c->add_option("--resolution", a->resolution, "Voxels along the longest side of the bounding box")
          ->check(CLI::Range(1, 1 << 20));
  vs->excludes(res);
  c->add_option("--method", a->method, "Interior distance: exact, chamfer (<3,4,5>), chamfer5 (5x5x5) or edt")
      ->check(CLI::IsMember({"exact", "chamfer", "chamfer5", "edt"}))
      ->capture_default_str();
  c->add_option("--band-in", a->band_in, "Voxels of depth stored inside (default: the whole interior)")
      ->check(finite_range(-HUGE_VAL, VS_VXM_MAX_BAND));
  c->add_option("--band-out", a->band_out, "Voxels of negative distance stored outside the surface")
      ->check(finite_range(0, VS_VXM_MAX_BAND))
      ->capture_default_str();
  c->add_option("--sign", a->sign,
                "Inside/outside: flood (exterior flood fill) or winding (fast winding number)")
      ->check(CLI::IsMember({"flood", "winding"}))
      ->capture_default_str();
  c->add_option("--union", a->union_mode,
                "Depth to the union of overlapping parts: auto (when parts overlap), on or off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  c->add_option("--encoding", a->encoding, "Stored values: f32 or i16 (quantized, scale in the header)")
      ->check(CLI::IsMember({"f32", "i16"}))
      ->capture_default_str();
  c->add_option("--threads", a->threads, "Worker threads (default: all cores)")->check(finite_non_negative());
  add_mesh_read_options(c, a->read);
  c->add_flag("-q,--quiet", a->quiet, "Print nothing but warnings and errors");
  c->add_flag("-v,--verbose", a->verbose, "Print the time each stage took");
  c->callback([a, &run] {
    run = [a] {
      if (a->voxel_size <= 0 && a->resolution <= 0)
        return fail("voxelize: give --voxel-size S or --resolution N", 2);
      return run_voxelize(*a);
    };
  });
}

}  // namespace voxshell::cli

// voxshell pointshell MESH -o OUT.vps: the point-shell pipeline (pointshell/point_shell.h).
#include <cstdio>
#include <memory>

#include "cli/common.h"
#include "formats/mesh.h"
#include "formats/pointshell_file.h"
#include "pointshell/point_shell.h"

namespace voxshell::cli {
namespace {

struct Args {
  std::string mesh, out, method = "poisson";
  double spacing = 0, density = 0, mass = 0;
  size_t points = 0;
  uint64_t seed = 1;
  int threads = 0;
  bool quiet = false, verbose = false;
  MeshReadOptions read;
};

int run_pointshell(const Args& a) {
  PointShellOptions opt;
  if (!parse_sampling(a.method, &opt.method)) return fail("unknown --method '" + a.method + "'", 2);
  opt.spacing = a.spacing;
  opt.points = a.points;
  opt.density = a.density;
  opt.mass = a.mass;
  opt.seed = a.seed;
  opt.progress = a.quiet ? nullptr : terminal_progress();
  const auto threads = limit_threads(a.threads);
  if (int rc = check_output(a.out, {a.mesh}, "--output")) return rc;
  auto mesh = load_mesh(a.mesh, a.read);
  if (!mesh.ok()) return fail(mesh.status());
  PointShellReport rep;
  auto shell = build_point_shell(mesh.value(), opt, &rep);
  if (!shell.ok()) return fail(shell.status().prefixed(a.mesh));
  print_warnings(a.mesh, rep.warnings);
  if (Status s = write_pointshell(shell.value(), a.out); !s.ok()) return fail(s);
  if (!a.quiet) {
    const PointShellData& s = shell.value();
    std::printf("%s: %zu points (%s sampling %zu, coverage fill %zu), spacing %.6g\n", a.out.c_str(),
                s.points.size(), sampling_name(s.method), rep.sampled, rep.added, s.spacing);
    std::printf(
        "  coverage      every surface point within %.6g of a point (largest gap at %zu probes %.6g)\n",
        rep.coverage_bound, rep.probes, rep.probe_gap);
    std::printf("  on surface    largest distance from a point to the mesh %.3g\n", rep.surface_error);
    std::printf("  mass          %.6g (volume %.6g, density %.6g, %s)\n", s.mass, s.volume, s.density,
                s.mass_from_closed_mesh ? "closed mesh" : "voxelized");
    std::printf("  center        %.6g %.6g %.6g\n", s.center_of_mass.x, s.center_of_mass.y,
                s.center_of_mass.z);
    std::printf("  principal     %.6g %.6g %.6g\n", s.principal_moments[0], s.principal_moments[1],
                s.principal_moments[2]);
    std::printf("  hierarchy     %zu spheres\n", s.nodes.size());
  }
  if (a.verbose) {
    print_stage_seconds(rep.stage_seconds);
  }
  return 0;
}

}  // namespace

void add_pointshell(CLI::App& app, Runner& run) {
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("pointshell",
                                   "Sample a dynamic object into a point shell with inward normals (.vps)");
  c->add_option("mesh", a->mesh, "Input mesh (.obj .stl .ply .off .gltf .glb)")->required();
  c->add_option("-o,--output", a->out, "Output point shell (.vps)")->required();
  auto* sp =
      c->add_option("--spacing", a->spacing, "Every surface point gets a shell point within this, mesh units")
          ->check(finite_positive());
  auto* np =
      c->add_option("--points", a->points, "About this many points (the spacing follows from the area)")
          ->check(CLI::Range(size_t(1), size_t(50000000)));
  sp->excludes(np);
  c->add_option("--method", a->method,
                "voxel (one point per surface voxel, McNeely 1999) or poisson (blue noise)")
      ->check(CLI::IsMember({"voxel", "poisson"}))
      ->capture_default_str();
  auto* de =
      c->add_option("--density", a->density, "Mass per unit volume (default 1)")->check(finite_positive());
  auto* ma = c->add_option("--mass", a->mass, "Total mass (the density follows from the volume)")
                 ->check(finite_positive());
  de->excludes(ma);
  c->add_option("--seed", a->seed, "Random seed of the poisson sampling")->capture_default_str();
  c->add_option("--threads", a->threads, "Worker threads (default: all cores)")->check(finite_non_negative());
  add_mesh_read_options(c, a->read);
  c->add_flag("-q,--quiet", a->quiet, "Print nothing but warnings and errors");
  c->add_flag("-v,--verbose", a->verbose, "Print the time each stage took");
  c->callback([a, &run] {
    run = [a] {
      if (a->spacing <= 0 && a->points == 0) return fail("pointshell: give --spacing S or --points N", 2);
      return run_pointshell(*a);
    };
  });
}

}  // namespace voxshell::cli

// voxshell check MESH [--json]: is this mesh fit to voxelize? (core/mesh_check.h)
#include <cstdio>

#include "cli/common.h"
#include "core/mesh_check.h"
#include "formats/describe.h"
#include "formats/mesh.h"

namespace voxshell::cli {
namespace {

int run_check(const std::string& path, bool json, const MeshReadOptions& read) {
  auto mesh = load_mesh(path, read);
  if (!mesh.ok()) return fail(mesh.status());
  const MeshCheck c = check_mesh(mesh.value());
  if (json) {
    std::printf("%s\n", describe_mesh_check(path, mesh.value(), c).dump(2).c_str());
    return 0;
  }
  std::printf("%s: %llu triangles, %llu vertices, %llu components\n", path.c_str(),
              (unsigned long long)c.triangles, (unsigned long long)c.vertices,
              (unsigned long long)c.components);
  std::printf("  bbox          (%.9g, %.9g, %.9g) .. (%.9g, %.9g, %.9g)\n", c.bbox_min.x, c.bbox_min.y,
              c.bbox_min.z, c.bbox_max.x, c.bbox_max.y, c.bbox_max.z);
  std::printf("  watertight    %s (%llu boundary, %llu non-manifold edges)\n", c.watertight ? "yes" : "no",
              (unsigned long long)c.boundary_edges, (unsigned long long)c.non_manifold_edges);
  std::printf("  orientation   %llu edges traversed the same way by both faces\n",
              (unsigned long long)c.inconsistent_edges);
  std::printf("  degenerate    %llu zero-area, %llu duplicate triangles\n",
              (unsigned long long)c.degenerate_triangles, (unsigned long long)c.duplicate_triangles);
  std::printf(
      "  self-intersections  %llu pairs, %llu triangles%s\n", (unsigned long long)c.self_intersecting_pairs,
      (unsigned long long)c.self_intersecting_triangles, c.self_intersections_complete ? "" : " at least");
  if (!c.self_intersections_complete)
    std::fprintf(
        stderr,
        "voxshell: warning: %s: the self-intersection test stopped after %llu candidate pairs (64 per "
        "triangle and 50 million more): the triangles' boxes overlap far more than a surface's do (a "
        "polygon fanned into thin triangles?); the counts are a lower bound\n",
        path.c_str(), (unsigned long long)c.self_intersection_candidates);
  if (c.watertight) std::printf("  volume        %.9g\n", c.volume);
  return 0;
}

}  // namespace

void add_check(CLI::App& app, Runner& run) {
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto read = std::make_shared<MeshReadOptions>();
  CLI::App* c = app.add_subcommand("check", "Report a mesh's size, topology, defects and volume");
  c->add_option("mesh", *path, "Input mesh (.obj .stl .ply .off .gltf .glb)")->required();
  c->add_flag("--json", *json, "Machine-readable output");
  add_mesh_read_options(c, *read);
  c->callback([=, &run] { run = [=] { return run_check(*path, *json, *read); }; });
}

}  // namespace voxshell::cli

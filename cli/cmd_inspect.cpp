// voxshell inspect FILE [--json]: what a voxshell file (voxmap or point shell) holds.
#include <cstdio>
#include <cstring>

#include "cli/common.h"
#include "formats/atomic_file.h"
#include "formats/describe.h"
#include "voxelizer/voxelize.h"
#include "voxshell/pointshell.h"
#include "voxshell/voxmap.h"
#include "voxshell/vps_layout.h"

namespace voxshell::cli {
namespace {

int inspect_pointshell(const std::string& path, const std::string& bytes, bool json) {
  vs_pointshell s;
  const vs_status st = vs_pointshell_open(bytes.data(), bytes.size(), VS_VERIFY_PAYLOAD, &s);
  if (st != VS_OK) return fail(path + ": " + vs_status_message(st) + " (not a valid .vps point shell)");
  const std::string hash = hex64(s.source_hash);
  if (json) {
    std::printf("%s\n", describe_pointshell(s, bytes.size()).dump(2).c_str());
    return 0;
  }
  std::printf("%s: point shell v%u, %u points (%s sampling), spacing %.9g\n", path.c_str(), s.version,
              s.point_count, s.method == VS_SAMPLING_VOXEL ? "voxel" : "poisson", s.spacing);
  std::printf(
      "  coverage      every surface point within %.9g of a point; points within %.3g of the surface\n",
      s.coverage, s.surface_error);
  std::printf("  bbox          %.9g %.9g %.9g .. %.9g %.9g %.9g\n", s.bbox_min[0], s.bbox_min[1],
              s.bbox_min[2], s.bbox_max[0], s.bbox_max[1], s.bbox_max[2]);
  std::printf("  mass          %.9g (volume %.9g, density %.9g, from the %s)\n", s.mass, s.volume, s.density,
              s.flags & VS_VPS_FLAG_CLOSED_MESH ? "closed mesh" : "voxelization");
  std::printf("  center        %.9g %.9g %.9g\n", s.center_of_mass[0], s.center_of_mass[1],
              s.center_of_mass[2]);
  for (int r = 0; r < 3; ++r)
    std::printf("  %s %.9g %.9g %.9g\n", r == 0 ? "inertia      " : "             ", s.inertia[r][0],
                s.inertia[r][1], s.inertia[r][2]);
  std::printf("  principal     %.9g %.9g %.9g\n", s.principal_moments[0], s.principal_moments[1],
              s.principal_moments[2]);
  std::printf("  hierarchy     %u spheres\n  source hash   %s\n  built with    %.*s\n", s.node_count,
              hash.c_str(), int(s.build_params_size), s.build_params);
  return 0;
}

int run_inspect(const std::string& path, bool json) {
  auto bytes = read_file_bytes(path);
  if (!bytes.ok()) return fail(bytes.status());
  if (bytes->size() >= 8 && std::memcmp(bytes->data(), VS_VPS_MAGIC, 8) == 0)
    return inspect_pointshell(path, *bytes, json);
  vs_voxmap m;
  const vs_status st = vs_voxmap_open(bytes->data(), bytes->size(), VS_VERIFY_PAYLOAD, &m);
  if (st == VS_ERR_BAD_MAGIC)
    return fail(path +
                ": not a voxshell file (unknown magic bytes); expected a .vxm voxmap or a .vps point shell");
  if (st != VS_OK) return fail(path + ": " + vs_status_message(st) + " (not a valid .vxm voxmap)");
  const std::string hash = hex64(m.source_hash);
  if (json) {
    std::printf("%s\n", describe_voxmap(m, bytes->size()).dump(2).c_str());
    return 0;
  }
  std::printf("%s: voxmap v%u, %ux%ux%u voxels of %.9g (%s, %s)\n", path.c_str(), m.version, m.dims[0],
              m.dims[1], m.dims[2], m.voxel_size, method_name(vs_method(m.method)),
              m.encoding == VS_ENCODING_F32 ? "f32" : "i16");
  std::printf("  origin        %.9g %.9g %.9g (minimum corner of voxel 0,0,0)\n", m.origin[0], m.origin[1],
              m.origin[2]);
  std::printf("  sign          %s; positive inside, negative outside\n",
              m.sign_mode == VS_SIGN_FLOOD ? "flood fill" : "winding number");
  if (m.band_in < 0)
    std::printf("  bands         whole interior; %.9g voxels outside\n", m.band_out);
  else
    std::printf("  bands         %.9g voxels inside, %.9g outside\n", m.band_in, m.band_out);
  std::printf("  values        %.9g .. %.9g\n", m.value_min, m.value_max);
  std::printf("  voxels        exterior %llu, surface %llu, interior %llu\n", (unsigned long long)m.counts[0],
              (unsigned long long)m.counts[1], (unsigned long long)m.counts[2]);
  std::printf("  source hash   %s\n  built with    %.*s\n", hash.c_str(), int(m.build_params_size),
              m.build_params);
  return 0;
}

}  // namespace

void add_inspect(CLI::App& app, Runner& run) {
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* c = app.add_subcommand("inspect", "Describe a voxshell file (.vxm voxmap or .vps point shell)");
  c->add_option("file", *path, "A .vxm voxmap or .vps point shell")->required();
  c->add_flag("--json", *json, "Machine-readable output");
  c->callback([=, &run] { run = [=] { return run_inspect(*path, *json); }; });
}

}  // namespace voxshell::cli

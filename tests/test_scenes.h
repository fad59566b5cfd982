// The scenes several tests share: a table and a cube to push onto it.
#pragma once
#include <string>

#include "benchmarks/analytic_shapes.h"
#include "formats/pointshell_file.h"
#include "formats/voxmap_file.h"
#include "pointshell/point_shell.h"
#include "voxelizer/voxelize.h"
#include "voxshell/simulation.h"

namespace voxshell::test {

// A 40 x 40 x 10 cm slab (top face at z = 0) in 2 mm voxels, exact distances, `band_in` voxels of depth
// stored (negative: all of it); and a 4 cm cube of 64 g (density 1000) as the shell, one point per 2 mm
// surface voxel. ok once both opened.
struct TableScene {
  std::string map_bytes, shell_bytes;
  vs_voxmap map{};
  vs_pointshell shell{};
  bool ok = false;
  double h = 0.002;
  explicit TableScene(double band_in = -1) {
    VoxelizeOptions o;
    o.voxel_size = h;
    o.band_in = band_in;
    auto m = voxelize(shapes::make_box({-0.2, -0.2, -0.1}, {0.2, 0.2, 0}), o);
    PointShellOptions po;
    po.method = VS_SAMPLING_VOXEL;
    po.spacing = 0.002;
    po.density = 1000;
    auto s = build_point_shell(shapes::make_box({-0.02, -0.02, 0}, {0.02, 0.02, 0.04}), po);
    if (!m.ok() || !s.ok()) return;
    map_bytes = encode_voxmap(m.value(), VS_ENCODING_F32);
    shell_bytes = encode_pointshell(s.value());
    ok = vs_voxmap_open(map_bytes.data(), map_bytes.size(), 0, &map) == VS_OK &&
         vs_pointshell_open(shell_bytes.data(), shell_bytes.size(), 0, &shell) == VS_OK;
  }
};

// A desktop device at 1 kHz: 8 N, 0.5 N m, 2000 N/m, 4000 N/s; contact stiffness 20000 N/m.
inline vs_sim_config table_config() {
  vs_sim_config c{};
  c.dt = 1e-3;
  c.contact_stiffness = 20000;
  c.limits = {8, 0.5, 2000, 4000, 0, {0, 0, 0}};
  return c;
}

}  // namespace voxshell::test

// The voxmap pipeline as stages (voxelize.h); each stage is in its own file, named in the includes below.
#include "voxelizer/voxelize.h"

#include <tbb/parallel_for.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/task_group.h"
#include "voxelizer/chamfer_distance.h"
#include "voxelizer/chamfer_distance_pass.h"
#include "voxelizer/distance_pass.h"
#include "voxelizer/edt_distance_pass.h"
#include "voxelizer/exact_distance_pass.h"
#include "voxelizer/flood_fill.h"
#include "voxelizer/inside_outside.h"
#include "voxelizer/scan_convert.h"
#include "voxelizer/sign_tests.h"
#include "voxelizer/signed_clamp.h"
#include "voxelizer/surface_seeds.h"
#include "voxelizer/union_surface.h"
#include "voxelizer/voxel_state.h"
#include "voxelizer/voxelize_setup.h"
#include "voxshell/version.h"

namespace voxshell {
namespace {

// What depends on the mesh alone is built alongside scan conversion and the flood fill: the sign tests (in
// sign_side, which the chamfer and EDT seeds wait for), the exact method's tree, and the distance grid filled
// with the far exterior value (its first touch, page faults the largest cost of a fill, then overlaps the
// serial parts of the stages; exact keeps the value outside the band, chamfer outside its reach, the EDT
// writes over it). Everything the tasks touch outlives the groups.
void start_side_builds(const VoxelizeOptions& opt, const VoxelGeometry& geo, SignedClamp clamp,
                       SignTests& signs, std::unique_ptr<TriangleBvh>& bvh, GridVector<float>& values,
                       WaitingTaskGroup& side, WaitingTaskGroup& sign_side) {
  const bool flood = opt.sign == SignMode::kFlood;
  if (geo.use_union || !flood)
    sign_side.run([&signs] {
      signs.orient();
      signs.build_winding();
    });
  if (!geo.use_union) {
    // chamfer and edt seed only the surface voxels, which surface_voxel_distance() finds without a tree.
    if (opt.method == VS_METHOD_EXACT)
      side.run([&bvh, &geo] { bvh = std::make_unique<TriangleBvh>(geo.triangles); });
    if (flood)
      sign_side.run([&signs] {
        signs.orient();
        signs.build_flood_signs();
      });
  }
  const size_t n = geo.grid.count();
  const float far_exterior = clamp.far_exterior();
  side.run([&values, n, far_exterior] {
    values.resize(n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 16), [&](const tbb::blocked_range<size_t>& r) {
      std::fill(values.begin() + ptrdiff_t(r.begin()), values.begin() + ptrdiff_t(r.end()), far_exterior);
    });
  });
}

void report_orientation(const FaceOrientation& o, size_t faces, VoxelizeReport& rep) {
  rep.reoriented_faces = o.flips;
  if (!o.flips) return;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "%zu of %zu faces are oriented against their neighbours; the signs take them reversed",
                o.flips, faces);
  rep.warnings.push_back({WarningCode::kReorientedFaces, o.flips, faces, buf});
}

Status distance_pass(vs_method method, const DistancePassInput& in, const SurfaceSeeds& seeds,
                     DistancePassOutput& out, Progress& progress, StageTimer& clock) {
  switch (method) {
    case VS_METHOD_EXACT:
      return exact_distance_pass(in, out, progress, clock);
    case VS_METHOD_EDT:
      return edt_distance_pass(in, seeds, out, clock);
    case VS_METHOD_CHAMFER:
      return chamfer_distance_pass(in, seeds, ChamferMask::kChamfer345, out, clock);
    case VS_METHOD_CHAMFER5:
      return chamfer_distance_pass(in, seeds, ChamferMask::kChamfer5x5x5, out, clock);
  }
  return Status{Code::kInvalidInput, "unknown method " + std::to_string(int(method)), "method"};
}

// The build parameters the file records (JSON, formats/VXM_SPEC.md): what made it, to reproduce it.
std::string build_params(const VoxelizeOptions& opt, const GridSpec& g, bool use_union, size_t triangles) {
  return nlohmann::ordered_json{{"tool", "voxshell " VS_VERSION_STRING},
                                {"method", method_name(opt.method)},
                                {"voxel_size", g.voxel_size},
                                {"resolution", opt.resolution},
                                {"band_in", opt.band_in},
                                {"band_out", opt.band_out},
                                {"sign", opt.sign == SignMode::kFlood ? "flood" : "winding"},
                                {"union", use_union},
                                {"triangles", triangles}}
      .dump();
}

}  // namespace

uint64_t estimate_memory(uint64_t voxels, uint64_t triangles, vs_method method, bool union_mode) {
  // state 1 + classes 1 + values 4 + encoded output up to 4.25 bytes a voxel (+ the span fill's stack).
  double per_voxel = 11.25;
  if (method == VS_METHOD_EXACT) per_voxel += 1;  // exterior band mask
  if (method == VS_METHOD_CHAMFER || method == VS_METHOD_CHAMFER5) per_voxel += 4;
  if (union_mode) per_voxel += 2;
  // Mesh copies, BVH and winding-number tree.
  const double per_triangle = union_mode ? 2000 : 600;
  return uint64_t(per_voxel * double(voxels) + per_triangle * double(triangles)) + (64u << 20);
}

StatusOr<VoxmapData> voxelize(const TriangleMesh& mesh, const VoxelizeOptions& opt, VoxelizeReport* report) {
  VoxelizeReport local_report;
  VoxelizeReport& rep = report ? *report : local_report;
  StageTimer clock(&rep.stage_seconds);
  Progress progress(opt.progress);
  RETURN_IF_ERROR(check_voxelize_options(mesh, opt));
  ASSIGN_OR_RETURN(VoxelGeometry geo, set_up_geometry(mesh, opt, rep));
  const GridSpec& g = geo.grid;
  const SignedClamp clamp = SignedClamp::of(opt.band_in, opt.band_out, g.voxel_size);
  const bool flood = opt.sign == SignMode::kFlood;
  SignTests signs(geo.vertices, mesh.triangles);
  std::unique_ptr<TriangleBvh> bvh;
  GridVector<float> values;
  WaitingTaskGroup side, sign_side;
  start_side_builds(opt, geo, clamp, signs, bvh, values, side, sign_side);

  VoxelStates state = open_states(g.count());
  std::vector<SurfaceHit> hits;
  RETURN_IF_ERROR(scan_convert(g, geo.triangles, state, geo.use_union ? &hits : nullptr, progress));
  clock.lap("scan conversion");
  std::vector<RowSpan> solid;  // each row's voxels that are not exterior (flood mode)
  if (flood) {
    flood_fill_exterior(g, state, &solid);
    clock.lap("flood fill");
  }
  const std::vector<RowSpan>* solid_rows = flood ? &solid : nullptr;
  // Outside union mode the chamfer and EDT seeds need no tree: they are found while it is being built.
  SurfaceSeeds seeds;
  if (opt.method != VS_METHOD_EXACT && !geo.use_union) {
    sign_side.wait();
    clock.lap("signs' structures (built alongside)");
    RETURN_IF_ERROR(
        find_surface_seeds(g, state, solid_rows, geo.triangles, nullptr, signs, progress, &seeds));
    clock.lap("surface distance");
  }
  sign_side.wait();
  side.wait();
  clock.lap("trees (built alongside)");
  report_orientation(signs.orientation(), mesh.triangles.size(), rep);
  if (geo.use_union) {
    ASSIGN_OR_RETURN(bvh, union_surface(mesh, geo, hits, signs, state, rep, progress, clock));
  }
  if (bvh) geo.triangles = {};
  // The triangles distances are measured to: the tree's when there is one (the union's boundary in union
  // mode).
  const std::vector<Triangle>& prims = bvh ? bvh->triangles() : geo.triangles;
  RETURN_IF_ERROR(classify_inside_outside(g, opt.sign, signs.winding(), state, rep, progress, clock));
  if (opt.method != VS_METHOD_EXACT && !seeds.found()) {
    RETURN_IF_ERROR(find_surface_seeds(g, state, solid_rows, prims, bvh.get(), signs, progress, &seeds));
    clock.lap("surface distance");
  }

  const DistancePassInput in{g, solid_rows, prims, bvh.get(), signs, clamp, flood && !geo.use_union};
  DistancePassOutput out{state, values};
  RETURN_IF_ERROR(distance_pass(opt.method, in, seeds, out, progress, clock));
  VoxmapData map;
  map.dims[0] = g.nx, map.dims[1] = g.ny, map.dims[2] = g.nz;
  map.origin = g.origin;
  map.voxel_size = g.voxel_size;
  map.method = opt.method;
  map.sign_mode = flood ? VS_SIGN_FLOOD : VS_SIGN_WINDING;
  map.band_in = opt.band_in;
  map.band_out = opt.band_out;
  map.source_hash = mesh.source_hash;
  map.values.swap(values);
  map.classes = std::move(state);  // classes now
  for (int c = 0; c < 3; ++c) rep.counts[c] = out.counts[c];
  map.build_params = build_params(opt, g, geo.use_union, mesh.triangles.size());
  progress.finish();
  clock.lap("classes");
  return map;
}

}  // namespace voxshell

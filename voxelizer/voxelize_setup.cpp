#include "voxelizer/voxelize_setup.h"

#include <tbb/parallel_invoke.h>

#include <cmath>
#include <string>

#include "core/proc_stats.h"
#include "core/strings.h"
#include "voxelizer/grid_triangles.h"
#include "voxelizer/union_boundary.h"
#include "voxshell/vxm_layout.h"

namespace voxshell {
namespace {

std::string gib(uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f GiB", double(bytes) / double(1ull << 30));
  return buf;
}

}  // namespace

Status check_voxelize_options(const TriangleMesh& mesh, const VoxelizeOptions& opt) {
  // The bands' limit is the file format's (a band wider than the largest grid means nothing).
  if (!std::isfinite(opt.band_out) || opt.band_out < 0 || opt.band_out > VS_VXM_MAX_BAND)
    return Status{Code::kInvalidInput,
                  "band_out must be a number of voxels in [0, 1048576], got " + format_number(opt.band_out),
                  "band_out"};
  if (std::isnan(opt.band_in) || std::isinf(opt.band_in) || opt.band_in > VS_VXM_MAX_BAND)
    return Status{Code::kInvalidInput,
                  "band_in must be a number of voxels up to 1048576 (negative: the whole interior), got " +
                      format_number(opt.band_in),
                  "band_in"};
  if (opt.voxel_size != 0 &&
      !(opt.voxel_size >= VS_VXM_MIN_VOXEL_SIZE && opt.voxel_size <= VS_VXM_MAX_VOXEL_SIZE))
    return Status{Code::kInvalidInput,
                  "voxel_size must be in [1e-9, 1e9] mesh units, got " + format_number(opt.voxel_size),
                  "voxel_size"};
  if (mesh.triangles.empty()) return Status{Code::kInvalidInput, "the mesh has no triangles"};
  return Status::Ok();
}

StatusOr<VoxelGeometry> set_up_geometry(const TriangleMesh& mesh, const VoxelizeOptions& opt,
                                        VoxelizeReport& rep) {
  const int margin = int(std::ceil(opt.band_out)) + 1;
  VoxelGeometry geo;
  ASSIGN_OR_RETURN(geo.grid,
                   make_grid(mesh.bbox_min(), mesh.bbox_max(), opt.voxel_size, opt.resolution, margin));
  const GridSpec& g = geo.grid;
  // Grid-local geometry, double precision, alongside the (serial) check for overlapping parts.
  bool overlapping = false;
  tbb::parallel_invoke(
      [&] {
        overlapping =
            opt.union_mode == UnionMode::kAuto && has_overlapping_components(mesh.vertices, mesh.triangles);
      },
      [&] { geo.triangles = grid_triangles(g, mesh.vertices, mesh.triangles, &geo.vertices); });
  geo.use_union = opt.union_mode == UnionMode::kOn || overlapping;
  rep.union_used = geo.use_union;
  rep.memory_estimate = estimate_memory(g.count(), mesh.triangles.size(), opt.method, geo.use_union);
  const uint64_t limit = opt.max_memory ? opt.max_memory : uint64_t(double(available_memory()) * 0.9);
  if (rep.memory_estimate > limit)
    return Status{Code::kTooLarge,
                  "the grid " + std::to_string(g.nx) + "x" + std::to_string(g.ny) + "x" +
                      std::to_string(g.nz) + " (" + std::to_string(g.count()) + " voxels) needs about " +
                      gib(rep.memory_estimate) + " but only " + gib(limit) +
                      " are available: use a larger voxel_size or a smaller resolution",
                  opt.voxel_size > 0 ? "voxel_size" : "resolution"};
  return geo;
}

}  // namespace voxshell

#include "voxelizer/grid.h"

#include <cmath>
#include <string>

#include "core/strings.h"
#include "voxshell/vxm_layout.h"

namespace voxshell {

StatusOr<GridSpec> make_grid(Vec3 lo, Vec3 hi, double voxel_size, int resolution, int margin) {
  if (!all_finite(lo) || !all_finite(hi))
    return Status{Code::kInvalidInput, "the mesh bounding box is not finite"};
  const Vec3 ext = hi - lo;
  const double longest = std::fmax(ext.x, std::fmax(ext.y, ext.z));
  double h = voxel_size;
  if (h <= 0) {
    if (resolution < 1)
      return Status{Code::kInvalidInput,
                    "give voxel_size > 0 or resolution >= 1, got voxel_size " + format_number(voxel_size) +
                        " and resolution " + std::to_string(resolution),
                    "voxel_size"};
    if (!(longest > 0))
      return Status{Code::kInvalidInput,
                    "the mesh has zero extent, so resolution cannot set the voxel size: give voxel_size",
                    "voxel_size"};
    h = longest / resolution;
  }
  if (!std::isfinite(h) || !(h >= VS_VXM_MIN_VOXEL_SIZE && h <= VS_VXM_MAX_VOXEL_SIZE)) {
    if (voxel_size > 0)
      return Status{Code::kInvalidInput,
                    "voxel_size must be in [1e-9, 1e9] mesh units (what a voxmap file can hold), got " +
                        format_number(h),
                    "voxel_size"};
    // Derived from the mesh: the mesh, not the option, is out of range.
    return Status{Code::kInvalidInput,
                  "the mesh's longest side, " + format_number(longest) + ", at resolution " +
                      std::to_string(resolution) + " gives voxels of " + format_number(h) +
                      ", outside the [1e-9, 1e9] mesh units a voxmap can hold: the mesh is "
                      "corrupt or in other units"};
  }
  if (margin < 0 || margin > int(VS_VXM_MAX_DIM))
    return Status{Code::kInvalidInput, "the band margin must be in [0, 1048576] voxels", "band_out"};
  GridSpec g;
  g.voxel_size = h;
  uint32_t* dims[3] = {&g.nx, &g.ny, &g.nz};
  for (int a = 0; a < 3; ++a) {
    // The small tolerance keeps an exact multiple (the longest side at --resolution) from gaining a voxel.
    const double cells = std::ceil(ext[a] / h * (1 - 1e-12));
    const double n = std::fmax(cells, 1.0) + 2.0 * margin;
    if (n > double(1u << 20))
      return Status{
          Code::kTooLarge,
          "the grid would have " + std::to_string(uint64_t(n)) +
              " voxels along one axis (limit 1048576): use a larger voxel_size (or a smaller resolution)",
          voxel_size > 0 ? "voxel_size" : "resolution"};
    *dims[a] = uint32_t(n);
    g.origin[a] = lo[a] + ext[a] * 0.5 - n * h * 0.5;
  }
  return g;
}

}  // namespace voxshell

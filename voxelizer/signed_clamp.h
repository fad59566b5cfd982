// The one rule by which every distance pass turns an unsigned distance in voxels into the value a voxmap
// stores: positive inside (depth), negative outside, clamped to the bands, in mesh units. Written once so
// that the exact, chamfer and EDT passes store bit-identical values for the same distance.
#pragma once
#include <algorithm>
#include <cmath>

namespace voxshell {

struct SignedClamp {
  double in_clamp;  // voxels of depth kept inside (+inf: the whole interior)
  double band_out;  // voxels of negative distance kept outside
  double h;         // the voxel size, mesh units

  // band_in < 0 means the whole interior.
  static SignedClamp of(double band_in, double band_out, double voxel_size) {
    return {band_in < 0 ? HUGE_VAL : band_in, band_out, voxel_size};
  }
  float inside(double d) const { return float(std::min(d, in_clamp) * h); }
  float outside(double d) const { return float(-std::min(d, band_out) * h); }
  float operator()(double d, bool is_inside) const { return is_inside ? inside(d) : outside(d); }
  // What every voxel beyond the exterior band holds.
  float far_exterior() const { return float(-band_out * h); }
};

}  // namespace voxshell

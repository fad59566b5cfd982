// The per-point part of vs_contact_pair(): depths and force sums over a contiguous range of shell points, in
// a portable scalar form (double) and an AVX-512 form (16 points at a time, float, gathers), chosen at
// start-up from the CPU (vs_cpu_isa(); a call's vs_contact_params.kernel can ask for the scalar one).
//
// Sums are kept in the shell's local frame, so that a point costs no rotation of its force or lever arm:
//   F = k R sum d_i N_i,   M = sum (p_i - C) x F_i = k R sum d_i (P_i - C_local) x N_i,
// with P_i, N_i the local point and normal, R the shell's rotation and C_local its center of mass.
#pragma once
#include <cstdint>
#include <cstring>

#include "voxel_value.h"
#include "voxshell/pointshell.h"

namespace voxshell::detail {

struct ContactFrame {
  const vs_voxmap* map;
  double R[3][3];     // shell-local to voxmap rotation
  double A[3][3];     // R / voxel_size
  double b[3];        // grid coordinates (voxel units) of the center of mass: u = A (P - C_local) + b
  double c_local[3];  // the center of mass, local
  double far;  // value_min rounded to float, as values are read: values at or below it are the far exterior
  bool trilinear;
  bool reverse;  // VS_CONTACT_REVERSE: a range's points last to first
};

struct ContactSums {
  double dn[3] = {0, 0, 0};   // sum d_i N_i
  double dqn[3] = {0, 0, 0};  // sum d_i (P_i - C_local) x N_i
  double max_depth = 0;
  uint32_t contacts = 0, evaluated = 0;
};

using ContactRangeFn = void (*)(const ContactFrame&, const vs_pointshell& shell, uint32_t first,
                                uint32_t count, ContactSums&);

void contact_range_scalar(const ContactFrame&, const vs_pointshell& shell, uint32_t first, uint32_t count,
                          ContactSums&);
// One point (index i) whose contribution counts `weight` times: a representative under a point budget.
void contact_point_weighted(const ContactFrame&, const vs_pointshell& shell, uint32_t i, double weight,
                            ContactSums&);
// Null where the compiler or the process lacks AVX-512 (simd_dispatch.h). It reads the shell's attached
// layout when shell.blocks is set and the voxmap's bricks when map->bricks is. Grids of 2^31 voxels or more
// take the scalar path.
ContactRangeFn contact_range_avx512();

}  // namespace voxshell::detail

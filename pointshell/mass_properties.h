// Mass properties of a solid at uniform density: mass, volume, center of mass, inertia tensor about the
// center of mass, principal moments and axes.
//  - From a closed triangle mesh: exact integrals of 1, x, y, z, x^2, y^2, z^2, xy, yz, zx over the enclosed
//  volume
//    by the divergence theorem, per triangle (D. Eberly, "Polyhedral Mass Properties (Revisited)", Geometric
//    Tools, 2002; after B. Mirtich, "Fast and Accurate Computation of Polyhedral Mass Properties", JGT 1(2),
//    1996), computed about the bounding-box center against cancellation. Orientation-independent: a mesh
//    whose faces turn inwards gives the same (positive) properties.
//  - From a voxelization (for meshes that are not closed): every inside voxel a uniform cube.
// Principal axes by cyclic Jacobi rotations (Golub & Van Loan 8.5), sorted by ascending moment, right-handed.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace voxshell {

struct MassProperties {
  double volume = 0, mass = 0, density = 0;
  Vec3 center_of_mass;
  double inertia[3][3] = {};         // about the center of mass: integral of (|r|^2 E - r r^T) dm
  double principal_moments[3] = {};  // ascending
  double principal_axes[3][3] = {};  // row r: unit axis of principal_moments[r]
  bool from_closed_mesh = false;
};

// Unit-density integrals; scale with with_density(). The mesh should be closed and consistently oriented.
MassProperties mesh_mass_properties(const std::vector<Vec3>& vertices,
                                    const std::vector<std::array<uint32_t, 3>>& triangles);

// Inside voxels of edge h at the given centers (unit density).
MassProperties voxel_mass_properties(const std::vector<Vec3>& centers, double h);

// Scales unit-density properties to a density (mass = density * volume) and fills the principal axes.
MassProperties with_density(MassProperties unit, double density);

// Eigen-decomposition of a symmetric 3x3 matrix: values ascending, rows of `vectors` the unit eigenvectors,
// right-handed.
void symmetric_eigen(const double m[3][3], double values[3], double vectors[3][3]);

}  // namespace voxshell

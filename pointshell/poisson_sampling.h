// Point shell by blue-noise sampling: weighted sample elimination (C. Yuksel, "Sample Elimination for
// Generating Poisson Disk Sample Sets", Computer Graphics Forum 34(2), Eurographics 2015). A dense sample,
// uniform by area (five candidates per output point), is thinned to the requested count by repeatedly
// removing the candidate with the most crowded neighbourhood: weight w(d) = (1 - d / d_max)^8 summed over
// neighbours closer than d_max, d_max the disk diameter of the best packing of that many points (2 sqrt(A /
// (2 sqrt(3) N))), distances under d_min = d_max (1 - (N / M)^1.5) 0.65 counted as d_min. Distances are
// Euclidean in 3D. Deterministic for a seed.
#pragma once
#include <cstdint>
#include <vector>

#include "core/progress.h"
#include "core/status.h"
#include "formats/mesh.h"
#include "pointshell/surface_sample.h"

namespace voxshell {

// The diameter d_max for `count` points on surface area `area`: the spacing that the count corresponds to.
double poisson_spacing(double area, double count);

StatusOr<std::vector<SurfaceSample>> poisson_samples(const TriangleMesh& mesh, size_t count, uint64_t seed,
                                                     Progress& progress);

}  // namespace voxshell

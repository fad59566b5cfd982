// Point shell by voxel sampling (W. McNeely, K. Puterbaugh and J. Troy, "Six Degree-of-Freedom Haptic
// Rendering Using Voxel Sampling", SIGGRAPH 1999): the surface is scan-converted at voxel size h (exact
// triangle-box tests, voxelizer/scan_convert.h) and every surface voxel contributes the point of the surface
// closest to its center (exact nearest-triangle search in double), with that triangle's normal. Voxels whose
// closest points coincide (around convex edges and corners) contribute one point.
#pragma once
#include <vector>

#include "core/progress.h"
#include "core/status.h"
#include "formats/mesh.h"
#include "pointshell/surface_sample.h"

namespace voxshell {

StatusOr<std::vector<SurfaceSample>> voxel_samples(const TriangleMesh& mesh, double h, Progress& progress);

}  // namespace voxshell

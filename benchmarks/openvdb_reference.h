// OpenVDB's mesh-to-volume conversion (tools::meshToSignedDistanceField, Museth 2013 "VDB", and the mesh
// conversion of OpenVDB's tools/MeshToVolume.h) on one of our grids, as the reference row of the benchmarks:
// index (i,j,k) at our voxel center, the whole interior, the same exterior band. Values come back in our sign
// convention (positive inside, mesh units). Kept in this one translation unit: OpenVDB's headers are heavy.
#pragma once
#include "core/grid_vector.h"
#include "formats/mesh.h"
#include "formats/voxmap_file.h"

namespace voxshell {

// The grid is like's (dims, origin, voxel size); band_out in voxels. convert_seconds, if given, receives the
// time of OpenVDB's conversion alone (not the copy into our grid), the figure the benchmarks compare.
GridVector<float> openvdb_signed_distance(const TriangleMesh& mesh, const VoxmapData& like, double band_out,
                                          double* convert_seconds = nullptr);

}  // namespace voxshell

#include "benchmarks/openvdb_reference.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>

#include <cfloat>
#include <chrono>

namespace voxshell {

GridVector<float> openvdb_signed_distance(const TriangleMesh& mesh, const VoxmapData& like, double band_out,
                                          double* convert_seconds) {
  openvdb::initialize();  // idempotent
  const double h = like.voxel_size;
  auto xform = openvdb::math::Transform::createLinearTransform(h);
  xform->postTranslate(
      openvdb::Vec3d(like.origin.x + 0.5 * h, like.origin.y + 0.5 * h, like.origin.z + 0.5 * h));
  std::vector<openvdb::Vec3s> pts;
  pts.reserve(mesh.vertices.size());
  for (const auto& p : mesh.vertices) pts.emplace_back(float(p.x), float(p.y), float(p.z));
  std::vector<openvdb::Vec3I> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  const std::vector<openvdb::Vec4I> quads;
  const auto t0 = std::chrono::steady_clock::now();
  openvdb::FloatGrid::Ptr vdb = openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(
      *xform, pts, tris, quads, float(band_out), FLT_MAX);
  if (convert_seconds)
    *convert_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  GridVector<float> out(like.count());
  auto acc = vdb->getConstAccessor();
  size_t v = 0;
  for (uint32_t k = 0; k < like.dims[2]; ++k)
    for (uint32_t j = 0; j < like.dims[1]; ++j)
      for (uint32_t i = 0; i < like.dims[0]; ++i, ++v)
        out[v] = -acc.getValue(openvdb::Coord(int(i), int(j), int(k)));
  return out;
}

}  // namespace voxshell

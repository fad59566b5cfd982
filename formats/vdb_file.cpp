#include "formats/vdb_file.h"

#include <openvdb/openvdb.h>

#include <cmath>

#include "core/strings.h"
#include "formats/atomic_file.h"

namespace voxshell {

namespace {
Status write_vdb_grid(const VoxmapData& m, const std::string& path);
}  // namespace

// OpenVDB's linear transforms refuse a scale whose cube is within its tolerance of 0 (voxels below about
// 1.45e-5 units) and throw for other maps it cannot build: each becomes a status naming the file.
Status write_vdb(const VoxmapData& m, const std::string& path) {
  const double h = m.voxel_size;
  if (!(h * h * h > 3e-15))
    return {Code::kInvalidInput,
            path + ": OpenVDB cannot hold a voxel size of " + format_number(h) +
                " (its transforms need voxel_size^3 > 3e-15, a voxel of at least 1.45e-5 units): export a "
                "voxmap of the mesh in smaller units (millimetres instead of metres, say)"};
  try {
    return write_vdb_grid(m, path);
  } catch (const std::exception& e) {
    return {Code::kInvalidInput, path + ": OpenVDB cannot write this voxmap: " + e.what()};
  }
}

namespace {
Status write_vdb_grid(const VoxmapData& m, const std::string& path) {
  openvdb::initialize();
  const float background = float(m.band_out * m.voxel_size);
  auto grid = openvdb::FloatGrid::create(background);
  grid->setName("voxmap");
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  auto xform = openvdb::math::Transform::createLinearTransform(m.voxel_size);
  xform->postTranslate(openvdb::Vec3d(m.origin.x + 0.5 * m.voxel_size, m.origin.y + 0.5 * m.voxel_size,
                                      m.origin.z + 0.5 * m.voxel_size));
  grid->setTransform(xform);
  auto acc = grid->getAccessor();
  size_t v = 0;
  for (uint32_t k = 0; k < m.dims[2]; ++k)
    for (uint32_t j = 0; j < m.dims[1]; ++j)
      for (uint32_t i = 0; i < m.dims[0]; ++i, ++v) {
        const float value = -m.values[v];
        if (m.classes[v] == VS_VOXEL_EXTERIOR && value >= background) continue;
        acc.setValue(openvdb::Coord(int(i), int(j), int(k)), value);
      }
  grid->insertMeta("voxshell_method", openvdb::StringMetadata(std::to_string(int(m.method))));
  grid->insertMeta("voxshell_sign_convention", openvdb::StringMetadata("openvdb: negative inside"));
  AtomicFile out(path);
  RETURN_IF_ERROR(out.status());
  try {
    openvdb::io::File file(out.temp_path());
    openvdb::GridPtrVec grids{grid};
    file.write(grids);
    file.close();
  } catch (const std::exception& e) {
    return {Code::kIoError, path + ": writing the OpenVDB file failed: " + e.what()};
  }
  return out.commit();
}
}  // namespace

StatusOr<VoxmapData> read_vdb(const std::string& path, const uint32_t dims[3]) {
  openvdb::initialize();
  openvdb::FloatGrid::Ptr grid;
  try {
    openvdb::io::File file(path);
    file.open();
    auto base = file.readGrid("voxmap");
    file.close();
    grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  } catch (const std::exception& e) {
    return Status{Code::kInvalidInput, path + ": not a readable OpenVDB voxmap: " + e.what()};
  }
  if (!grid) return Status{Code::kInvalidInput, path + ": the grid 'voxmap' is not a float grid"};
  VoxmapData m;
  for (int a = 0; a < 3; ++a) m.dims[a] = dims[a];
  m.voxel_size = grid->voxelSize()[0];
  const openvdb::Vec3d c0 = grid->transform().indexToWorld(openvdb::Vec3d(0, 0, 0));
  m.origin = {c0.x() - 0.5 * m.voxel_size, c0.y() - 0.5 * m.voxel_size, c0.z() - 0.5 * m.voxel_size};
  m.band_out = grid->background() / m.voxel_size;
  m.values.resize(m.count());
  m.classes.assign(m.count(), VS_VOXEL_EXTERIOR);
  auto acc = grid->getConstAccessor();
  size_t v = 0;
  for (uint32_t k = 0; k < dims[2]; ++k)
    for (uint32_t j = 0; j < dims[1]; ++j)
      for (uint32_t i = 0; i < dims[0]; ++i, ++v)
        m.values[v] = -acc.getValue(openvdb::Coord(int(i), int(j), int(k)));
  return m;
}

}  // namespace voxshell

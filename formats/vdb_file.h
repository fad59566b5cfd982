// OpenVDB export of a voxmap. OpenVDB's level-set convention is the opposite of voxshell's: negative inside,
// positive outside. The exported FloatGrid (class level set, name "voxmap") therefore holds minus the
// voxmap's values, its background is +band_out voxels (the far exterior), and its transform maps index
// (i,j,k) to the voxel center origin + (i+0.5, j+0.5, k+0.5) * voxel_size, so index coordinates equal
// voxshell's voxel indices. Every voxel that is not far exterior (interior, surface, and exterior within the
// band) is active.
#pragma once
#include <string>

#include "core/status.h"
#include "formats/voxmap_file.h"

namespace voxshell {

Status write_vdb(const VoxmapData& map, const std::string& path);

// Reads the grid named "voxmap" back into a dense voxmap of the given dims (for tests and round trips):
// values in voxshell's sign convention; voxels the file leaves inactive read as its background.
StatusOr<VoxmapData> read_vdb(const std::string& path, const uint32_t dims[3]);

}  // namespace voxshell

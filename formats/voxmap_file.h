// The compact voxmap file (.vxm): writer, and a reader that returns the offline representation. The format is
// specified in formats/VXM_SPEC.md; the runtime (runtime/include/voxshell/voxmap.h) reads the same bytes in
// place.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/grid_vector.h"
#include "core/status.h"
#include "core/vec3.h"
#include "voxshell/voxmap.h"

namespace voxshell {

struct VoxmapData {
  uint32_t dims[3] = {0, 0, 0};
  Vec3 origin;
  double voxel_size = 0;
  vs_method method = VS_METHOD_EXACT;
  vs_sign_mode sign_mode = VS_SIGN_FLOOD;
  double band_in = -1;  // voxels; negative: the whole interior
  double band_out = 0;  // voxels
  uint64_t source_hash = 0;
  std::string build_params;     // JSON
  GridVector<float> values;     // signed distance at voxel centers, mesh units, x fastest
  GridVector<uint8_t> classes;  // vs_voxel_class per voxel

  size_t count() const { return size_t(dims[0]) * dims[1] * dims[2]; }
  double value_min() const { return -band_out * voxel_size; }
};

// "exact", "chamfer", "chamfer5", "edt" ("unknown" for another value); parse_method() the reverse.
const char* method_name(vs_method m);
bool parse_method(const std::string& s, vs_method* m);

// Serializes to the .vxm bytes (f32, or i16 with the scale chosen from the value range).
std::string encode_voxmap(const VoxmapData& map, vs_encoding encoding);

// True when the file starts with the .vxm magic.
bool is_voxmap_file(const std::string& path);

// Writes atomically (temporary file, then rename).
Status write_voxmap(const VoxmapData& map, vs_encoding encoding, const std::string& path);

// Reads and fully verifies (header and payload checksums) a .vxm file.
StatusOr<VoxmapData> read_voxmap(const std::string& path, vs_encoding* encoding = nullptr);

}  // namespace voxshell

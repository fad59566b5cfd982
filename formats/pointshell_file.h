// The compact point-shell file (.vps, formats/VPS_SPEC.md): writer, and a reader built on the runtime's.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/vec3.h"
#include "voxshell/pointshell.h"

namespace voxshell {

struct PointShellData {
  vs_sampling method = VS_SAMPLING_VOXEL;
  bool mass_from_closed_mesh = false;
  double spacing = 0, coverage = 0, surface_error = 0;
  Vec3 bbox_min, bbox_max;
  double mass = 0, volume = 0, density = 0;
  Vec3 center_of_mass;
  double inertia[3][3] = {}, principal_moments[3] = {}, principal_axes[3][3] = {};
  uint64_t source_hash = 0;
  std::string build_params;                           // JSON
  std::vector<std::array<float, 3>> points, normals;  // object frame, mesh units; unit inward normals
  std::vector<vs_pointshell_node> nodes;              // root first, breadth-first
};

std::string encode_pointshell(const PointShellData& shell);

// Writes atomically (temporary file, then rename).
Status write_pointshell(const PointShellData& shell, const std::string& path);

// Reads and fully verifies (checksums, hierarchy, finite values) a .vps file.
StatusOr<PointShellData> read_pointshell(const std::string& path);

// True if the file starts with the .vps magic bytes.
bool is_pointshell_file(const std::string& path);

// Exports: PLY with per-vertex normals (binary little-endian; opens in MeshLab), and a Draco point cloud with
// positions (14-bit) and normals (10-bit) quantized, in the shell's point order.
Status write_points_ply(const PointShellData& shell, const std::string& path);
Status write_points_draco(const PointShellData& shell, const std::string& path);

}  // namespace voxshell

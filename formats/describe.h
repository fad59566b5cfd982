// What `voxshell check` and `voxshell inspect` report, as JSON values (the keys their --json output
// documents), for the command line and for anything that records them (a batch job's asset records).
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "core/mesh_check.h"
#include "core/triangle_mesh.h"
#include "voxshell/haptic_loop.h"
#include "voxshell/pointshell.h"
#include "voxshell/voxmap.h"

namespace voxshell {

// A mesh's check (check_mesh()), as read from `file`.
nlohmann::json describe_mesh_check(const std::string& file, const TriangleMesh& mesh, const MeshCheck& check);

// An opened voxmap or point shell whose file has file_bytes bytes.
nlohmann::json describe_voxmap(const vs_voxmap& map, uint64_t file_bytes);
nlohmann::json describe_pointshell(const vs_pointshell& shell, uint64_t file_bytes);

// A haptic loop's statistics (vs_loop_get_stats()).
nlohmann::json describe_loop_stats(const vs_loop_stats& stats);

// A 64-bit hash as 16 hexadecimal digits.
std::string hex64(uint64_t v);

}  // namespace voxshell

// Force accuracy: the VPS contact wrench against the one each shell point's exact depth would give, over
// random contact poses, by voxel size, shell spacing and depth mode, and the force's continuity as the shell
// slides along the surface (forces_bench.cpp says how). What `voxshell bench forces` runs.
#pragma once
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/status.h"

namespace voxshell::bench {

struct ForcesOptions {
  std::string static_mesh, dynamic_mesh;
  std::vector<int> resolutions{32, 64, 128};
  std::vector<double> spacings{0.05, 0.025, 0.0125};  // of the dynamic object's bounding-box diagonal
  int poses = 200;
  uint64_t seed = 1;
};

// One JSON row per resolution, spacing and depth mode (the keys of benchmarks/results/forces.json), handed
// to on_row as it is measured and returned all together.
StatusOr<std::vector<nlohmann::json>> measure_forces(
    const ForcesOptions& options, const std::function<void(const nlohmann::json&)>& on_row);

// The Markdown table of those rows: its header, and one line a row.
std::string forces_table_header();
std::string forces_table_row(const nlohmann::json& row);

}  // namespace voxshell::bench

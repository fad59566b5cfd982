// voxshell bench forces: VPS force and torque against a reference that uses each shell point's exact
// penetration depth, over random contact poses, as a function of voxel size and shell spacing; and the
// force's continuity as a shell slides along the surface (issue 5, "Force accuracy").
#pragma once
#include <string>
#include <vector>

namespace voxshell::cli {

struct ForcesArgs {
  std::string static_mesh, dynamic_mesh;
  std::vector<int> resolutions{32, 64, 128};
  std::vector<double> spacings{0.05, 0.025, 0.0125};  // of the dynamic object's bounding-box diagonal
  int poses = 200;
  uint64_t seed = 1;
  bool json = false;
};

int run_bench_forces(const ForcesArgs& a);

}  // namespace voxshell::cli

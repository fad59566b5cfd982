// voxshell bench stability: the numerical extremes of issue 5, each a case with a stated expectation that is
// measured and checked (offline: offsets, scales, slivers, degenerate and duplicate faces, inconsistent
// orientation, thin walls, sub-voxel meshes, holes, the largest grid; runtime: deep penetration, stiffness,
// time step, fast spin, huge and non-finite device input). ctest runs it with --check.
#pragma once

namespace voxshell::cli {

struct StabilityArgs {
  bool json = false;
  bool check = false;  // exit 1 if a case misses its expectation
  // Build the largest grid that fits (exact, a cube; about 20 GiB and minutes on a 24 GiB machine) instead of
  // only reporting its estimate.
  bool build_largest = false;
};

int run_bench_stability(const StabilityArgs& a);

}  // namespace voxshell::cli

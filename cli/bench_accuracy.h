// voxshell bench accuracy: each distance method's time, peak memory and error against exact distance (issue
// 5).
#pragma once
#include <string>
#include <vector>

namespace voxshell::cli {

struct AccuracyArgs {
  std::vector<std::string> meshes;
  std::vector<int> resolutions{32, 64, 128, 256};
  std::vector<std::string> methods{"exact", "edt", "chamfer", "chamfer5", "openvdb"};
  int repeats = 3;
  size_t samples = 100000;
  double band_out = 3;
  bool json = false, csv = false;
  bool check = false;    // exit 1 if a method leaves its stated error envelope (see bench_accuracy.cpp)
  bool winding = false;  // our methods' inside from the winding number (--sign winding), for open meshes
};

int run_bench_accuracy(const AccuracyArgs& a);

}  // namespace voxshell::cli

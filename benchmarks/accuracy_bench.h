// The voxmap methods' speed and accuracy (`voxshell bench accuracy`, benchmarks/run_accuracy): per mesh,
// resolution and method, the build time, the peak memory, and the error of the stored distances against the
// exact signed distance to the triangles at random voxel centers and points (accuracy_bench.cpp says how),
// each method held to the error envelope it states.
#pragma once
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/status.h"

namespace voxshell::bench {

struct AccuracyOptions {
  std::vector<std::string> meshes;
  std::vector<int> resolutions{32, 64, 128, 256};
  std::vector<std::string> methods{"exact", "edt", "chamfer", "chamfer5", "openvdb"};
  int repeats = 3;
  size_t samples = 100000;
  double band_out = 3;
  bool winding = false;  // our methods' inside from the winding number, for open meshes
};

struct ErrorStats {
  double max = 0, rms = 0, p99 = 0;  // voxels
};

struct DepthBin {
  double from = 0, to = 0;  // exact depth, voxels (to: +inf for the last)
  size_t count = 0;
  double max = 0, rms = 0;
};

struct AccuracyRow {
  std::string mesh, method;
  int resolution = 0;
  uint32_t dims[3] = {0, 0, 0};
  double seconds = 0;                     // median build time (OpenVDB: its conversion alone)
  uint64_t peak = 0;                      // peak resident memory of a build, bytes
  double h = 0;                           // voxel size
  ErrorStats center, nearest, trilinear;  // at voxel centers; at points, through the runtime's two lookups
  double wrong_side = 0;
  double unresolved = 0;  // assemblies: the share of samples whose reference is unresolved (left out)
  double sealed = 0;      // assemblies: the share in sealed voids (outside every part, held interior)
  std::vector<DepthBin> by_depth;
  size_t violations = 0;  // sampled centers outside the method's envelope
  std::string first_violation;
};

// Rows in order (mesh, resolution, method), handed to on_row as each is measured; on_note gets remarks about
// a mesh (an assembly measured to its union). kInvalidInput with field "methods" for an unknown method.
StatusOr<std::vector<AccuracyRow>> measure_accuracy(const AccuracyOptions& options,
                                                    const std::function<void(const AccuracyRow&)>& on_row,
                                                    const std::function<void(const std::string&)>& on_note);

// An assembly of overlapping parts: closed parts have a stated envelope (to their union), open ones none.
enum class Assembly { kNone, kClosedParts, kOpenParts };

// The envelope a method states at exact depth d (voxels), in voxels; negative: none (OpenVDB, open parts).
double accuracy_envelope(const std::string& method, double d, Assembly assembly);

std::string accuracy_table_header();
std::string accuracy_table_row(const AccuracyRow& row);
nlohmann::json accuracy_json(const std::vector<AccuracyRow>& rows);
std::string accuracy_csv(const std::vector<AccuracyRow>& rows);
// One line for each row that leaves its method's envelope: where, how often, and its first violation.
std::vector<std::string> accuracy_violations(const std::vector<AccuracyRow>& rows);

// "32,64,128": numbers from 8 to max; kInvalidInput (field "resolutions") otherwise.
StatusOr<std::vector<int>> parse_resolutions(const std::string& list, int max);

}  // namespace voxshell::bench

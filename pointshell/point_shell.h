// Builds a point shell (voxshell's .vps) from a triangle mesh: surface samples by one of the methods, the
// coverage guarantee (coverage.h), inward normals, mass properties and the sphere hierarchy. Build once; the
// runtime reads the result.
#pragma once
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/progress.h"
#include "core/stage_timer.h"
#include "core/status.h"
#include "core/warning.h"
#include "formats/mesh.h"
#include "formats/pointshell_file.h"

namespace voxshell {

struct PointShellOptions {
  vs_sampling method = VS_SAMPLING_POISSON;
  double spacing = 0;  // mesh units; or
  size_t points = 0;   // about this many points (the spacing is derived from the area)
  double density = 0;  // mass per unit volume; or
  double mass = 0;     // total mass; neither: density 1 (mass = volume)
  uint64_t seed = 1;   // poisson sampling
  ProgressFn progress;
};

struct PointShellReport {
  Warnings warnings;    // codes and numbers (core/warning.h)
  bool closed = false;  // watertight mesh: mass properties from it, else from a voxelization
  double area = 0;
  size_t sampled = 0;  // points from the sampling method
  size_t added = 0;    // points added by the coverage fill
  size_t probes = 0;
  double probe_gap = 0, coverage_bound = 0, surface_error = 0;
  StageSeconds stage_seconds;
};

const char* sampling_name(vs_sampling m);
bool parse_sampling(const std::string& s, vs_sampling* m);

StatusOr<PointShellData> build_point_shell(const TriangleMesh& mesh, const PointShellOptions& options,
                                           PointShellReport* report = nullptr);

}  // namespace voxshell

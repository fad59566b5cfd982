// The voxmap pipeline (McNeely, Puterbaugh & Troy, "Six Degree-of-Freedom Haptic Rendering Using Voxel
// Sampling", SIGGRAPH 1999; lecture "The Voxmap-Pointshell Approach"): scan-convert the surface, flood-fill
// the exterior from the grid border, mark the rest interior, and store at every voxel center its signed
// distance to the surface: positive inside (penetration depth), negative outside, in the mesh's units.
//
// Methods: exact (nearest triangle per voxel through a BVH, double precision), chamfer and chamfer5 (two-pass
// propagation from exactly seeded surface voxels), edt (exact Euclidean transform to the surface voxels, then
// the distance to the nearest surface voxel's closest triangle: 0 <= error <= sqrt(3) voxels).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/progress.h"
#include "core/stage_timer.h"
#include "core/status.h"
#include "core/warning.h"
#include "formats/mesh.h"
#include "formats/voxmap_file.h"

namespace voxshell {

enum class SignMode { kFlood, kWinding };
enum class UnionMode { kAuto, kOn, kOff };

struct VoxelizeOptions {
  double voxel_size = 0;  // mesh units; or
  int resolution = 0;     // voxels along the longest side of the bounding box
  vs_method method = VS_METHOD_EXACT;
  double band_in = -1;  // voxels; negative: the whole interior
  double band_out = 3;  // voxels of negative (exterior) distances kept around the surface
  SignMode sign = SignMode::kFlood;
  UnionMode union_mode = UnionMode::kAuto;
  uint64_t max_memory = 0;  // bytes; 0: what the machine has available
  ProgressFn progress;
};

struct VoxelizeReport {
  Warnings warnings;               // codes and numbers (core/warning.h); none for a clean closed mesh
  uint64_t counts[3] = {0, 0, 0};  // exterior, surface, interior
  bool union_used = false;
  uint64_t buried_surface_voxels = 0, contested_triangles = 0, union_fragments = 0;
  // Union mode: surface voxels signed by pseudonormals (no face crosses another part, the parts share no
  // vertex, the surface is closed) rather than by the parts' winding numbers.
  bool union_pseudonormal_signs = false;
  uint64_t leak_samples = 0, leak_mismatches = 0;  // flood fill against the winding number
  size_t reoriented_faces = 0;                     // faces the sign tests take reversed (orient_faces())
  bool leak_check_skipped =
      false;  // the mesh is closed (no boundary edge, mod 2): the flood fill cannot leak
  uint64_t memory_estimate = 0;
  StageSeconds stage_seconds;
};

// Bytes the pipeline needs for a grid of `voxels` and a mesh of `triangles`.
uint64_t estimate_memory(uint64_t voxels, uint64_t triangles, vs_method method, bool union_mode);

StatusOr<VoxmapData> voxelize(const TriangleMesh& mesh, const VoxelizeOptions& options,
                              VoxelizeReport* report = nullptr);

}  // namespace voxshell

// The coverage guarantee of a point shell: every point of the surface has a shell point within the spacing S.
//
// Probes: every triangle is cut into m^2 similar sub-triangles (m from its longest edge) and their corners
// are the probes, so that every surface point lies within delta = S / 4 of a probe (a point of a triangle is
// within longest edge / sqrt(3) of one of its corners); a sliver, for which that lattice would be far larger
// than its area needs, is probed along rows parallel to its longest edge instead, with the same delta. Each
// probe farther than S - delta from every shell point becomes a shell point itself (greedily, in a fixed
// order, carrying its triangle's normal). After that every probe is within S - delta of a point, so every
// surface point is within S. The report gives the largest probe gap measured and the resulting bound, gap +
// delta <= S.
#pragma once
#include <cstddef>
#include <vector>

#include "core/progress.h"
#include "formats/mesh.h"
#include "pointshell/surface_sample.h"

namespace voxshell {

struct CoverageReport {
  size_t probes = 0;
  size_t added = 0;         // shell points added where the sampling left a gap
  double probe_gap = 0;     // largest distance from a probe to its nearest shell point, after the additions
  double probe_radius = 0;  // delta: every surface point is this close to a probe
  double bound = 0;     // probe_gap + probe_radius: every surface point is this close to a shell point (<= S)
  size_t too_many = 0;  // > 0: the fill stopped after adding more than this many points (see below)
};

// The fill adds at most max(4 x the sampled points, this): gaps wider than that are triangles far longer than
// the spacing (a corrupt vertex far away), and build_point_shell refuses them instead of probing on.
inline constexpr size_t max_added_floor = 1000000;

CoverageReport ensure_coverage(const TriangleMesh& mesh, double spacing, std::vector<SurfaceSample>& samples,
                               Progress& progress);

// The probes ensure_coverage will take, without taking them: linear in the area over spacing^2 and in the
// edge lengths over the spacing (slivers are probed by rows, not by a lattice that grows with the square of
// their longest edge). build_point_shell refuses more than kMaxCoverageProbes, about a minute of probing.
uint64_t coverage_probe_count(const TriangleMesh& mesh, double spacing);
inline constexpr uint64_t kMaxCoverageProbes = 200000000;

}  // namespace voxshell

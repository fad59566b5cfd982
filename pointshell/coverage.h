// The coverage guarantee of a point shell: every point of the surface has a shell point within the spacing S.
//
// Probes: every triangle is cut into m^2 similar sub-triangles (m from its longest edge) and their corners
// are the probes, so that every surface point lies within delta = S / 4 of a probe (a point of a triangle is
// within longest edge / sqrt(3) of one of its corners). Each probe farther than S - delta from every shell
// point becomes a shell point itself (greedily, in a fixed order, carrying its triangle's normal). After that
// every probe is within S - delta of a point, so every surface point is within S. The report gives the
// largest probe gap measured and the resulting bound, gap + delta <= S.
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
  double bound = 0;  // probe_gap + probe_radius: every surface point is this close to a shell point (<= S)
};

CoverageReport ensure_coverage(const TriangleMesh& mesh, double spacing, std::vector<SurfaceSample>& samples,
                               Progress& progress);

}  // namespace voxshell

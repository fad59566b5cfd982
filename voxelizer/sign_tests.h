// The tests that tell inside from outside, built from the mesh alone (the voxelizer builds them alongside
// scan conversion): the faces' orientation (orient_faces()), the generalized winding number (winding mode,
// union mode, the flood fill's leak check), the angle-weighted pseudonormals (a closed mesh's surface voxels
// in flood mode), and an assembly's per-part winding numbers (union mode). surface_inside() picks among them
// for a surface voxel's center, from its nearest point on the surface.
//
// Both sign tests assume one orientation: faces that disagree with their neighbours are taken reversed, in
// the winding number's copy of the triangles and in the pseudonormals.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/vec3.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/edge_runs.h"
#include "voxelizer/fast_winding_number.h"
#include "voxelizer/orient_faces.h"
#include "voxelizer/pseudonormal_sign.h"
#include "voxelizer/union_boundary.h"

namespace voxshell {

class SignTests {
 public:
  // vertices in grid-local coordinates; both must outlive the tests (the pseudonormals keep the triangles).
  SignTests(const std::vector<Vec3>& vertices, const std::vector<std::array<uint32_t, 3>>& triangles)
      : vertices_(vertices), triangles_(triangles) {}

  // The faces' orientation, and the triangles reversed where it says. Before any of the builds below.
  void orient();
  // The winding number of the oriented triangles.
  void build_winding();
  // The pseudonormals (flood mode), and the winding number too where the surface has a boundary (mod 2): the
  // flood fill can leak only then, and the leak check needs it.
  void build_flood_signs();
  // Union mode with no face crossing another part: the pseudonormals, kept only where the surface is closed.
  // True if kept.
  bool build_union_pseudonormals();
  void set_parts(std::unique_ptr<PartWinding> parts) { parts_ = std::move(parts); }

  // Whether the center p of a surface voxel lies inside, from its nearest point on `on` (the triangles the
  // hit indexes): on the surface counts as inside; then the pseudonormals where built, else the parts'
  // winding numbers (union mode), else the winding number.
  bool surface_inside(Vec3 p, const TriangleBvh::Hit& hit, const std::vector<Triangle>& on) const {
    if (hit.dist2 == 0) return true;
    if (pseudo_) return pseudo_->inside(p, hit.point, on[hit.triangle].source, hit.feature);
    if (parts_) return parts_->inside_any(p);
    return (*winding_)(p) >= 0.5;
  }

  const FaceOrientation& orientation() const { return orientation_; }
  // Null unless built (build_winding(), or build_flood_signs() on a surface with a boundary).
  const FastWindingNumber* winding() const { return winding_.get(); }
  PartWinding* parts() const { return parts_.get(); }

 private:
  const std::vector<Vec3>& vertices_;
  const std::vector<std::array<uint32_t, 3>>& triangles_;
  EdgeRuns edges_;  // shared by the orientation and the pseudonormals
  FaceOrientation orientation_;
  std::vector<std::array<uint32_t, 3>> oriented_;  // the triangles, reversed where orientation_ says
  std::unique_ptr<FastWindingNumber> winding_;
  std::unique_ptr<PseudonormalSign> pseudo_;
  std::unique_ptr<PartWinding> parts_;
};

}  // namespace voxshell

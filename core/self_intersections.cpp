// Self-intersections of a triangle soup with CGAL: candidate pairs from box intersection (Zomorodian &
// Edelsbrunner's streamed segment tree, CGAL::box_intersection_d), then exact predicates
// (Exact_predicates_inexact_constructions_kernel). Neighbours are handled as CGAL's own self-intersection
// test does: faces sharing a vertex intersect only if an opposite edge of one meets the other; faces sharing
// an edge only if they are coplanar and fold over each other. This is the only translation unit that includes
// CGAL.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>

#include "core/mesh_check.h"
#include "core/point_triangle_distance.h"

namespace voxshell {

SelfIntersections find_self_intersections(const TriangleMesh& mesh, std::vector<uint8_t>* flagged,
                                          uint64_t budget) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using P = K::Point_3;
  using Box = CGAL::Box_intersection_d::Box_with_handle_d<double, 3, std::size_t,
                                                          CGAL::Box_intersection_d::ID_EXPLICIT>;
  const auto& V = mesh.vertices;
  const auto& T = mesh.triangles;
  auto point = [&](uint32_t v) { return P(V[v].x, V[v].y, V[v].z); };
  std::vector<Box> boxes;
  boxes.reserve(T.size());
  for (std::size_t t = 0; t < T.size(); ++t) {
    const Vec3 a = V[T[t][0]], b = V[T[t][1]], c = V[T[t][2]];
    if (T[t][0] == T[t][1] || T[t][1] == T[t][2] || T[t][0] == T[t][2] || is_degenerate(a, b, c)) continue;
    const Vec3 lo = vmin(a, vmin(b, c)), hi = vmax(a, vmax(b, c));
    double blo[3] = {lo.x, lo.y, lo.z}, bhi[3] = {hi.x, hi.y, hi.z};
    boxes.emplace_back(blo, bhi, t);
  }
  if (flagged) flagged->assign(T.size(), 0);
  uint64_t pairs = 0, candidates = 0;
  struct Budget {};  // thrown out of CGAL's traversal when the budget is spent
  auto test = [&](const Box& bx, const Box& by) {
    if (++candidates > budget) throw Budget{};
    const auto& t1 = T[bx.handle()];
    const auto& t2 = T[by.handle()];
    int shared = 0, s1[3], s2[3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (t1[i] == t2[j]) {
          s1[shared] = i;
          s2[shared] = j;
          ++shared;
        }
    bool hit = false;
    const K::Triangle_3 a(point(t1[0]), point(t1[1]), point(t1[2])),
        b(point(t2[0]), point(t2[1]), point(t2[2]));
    if (shared == 0) {
      hit = CGAL::do_intersect(a, b);
    } else if (shared == 1) {
      const int i = s1[0], j = s2[0];
      const K::Segment_3 ea(point(t1[(i + 1) % 3]), point(t1[(i + 2) % 3]));
      const K::Segment_3 eb(point(t2[(j + 1) % 3]), point(t2[(j + 2) % 3]));
      hit = CGAL::do_intersect(ea, b) || CGAL::do_intersect(eb, a);
    } else if (shared == 2) {
      const P p = point(t1[s1[0]]), q = point(t1[s1[1]]);
      const P r = point(t1[3 - s1[0] - s1[1]]), s = point(t2[3 - s2[0] - s2[1]]);
      hit = CGAL::coplanar(p, q, r, s) && CGAL::coplanar_orientation(p, q, r, s) == CGAL::POSITIVE;
    }  // shared == 3: a duplicate face, reported as such
    if (hit) {
      ++pairs;
      if (flagged) (*flagged)[bx.handle()] = (*flagged)[by.handle()] = 1;
    }
  };
  SelfIntersections r;
  try {
    CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), test);
    r.complete = true;
  } catch (const Budget&) {
    r.complete = false;
  }
  r.pairs = pairs;
  r.candidates = std::min(candidates, budget);
  return r;
}

}  // namespace voxshell

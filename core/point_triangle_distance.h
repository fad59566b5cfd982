// Closest point on a triangle to a point, in double precision.
// Follows C. Ericson, "Real-Time Collision Detection" (2005), 5.1.5: Voronoi regions of the vertices, edges
// and face tested in turn with barycentric dot products. Degenerate triangles (collinear or coincident
// vertices), for which the face region's denominator vanishes, fall back to the closest of the three edges,
// so that no NaN can arise. The feature that holds the closest point is returned for pseudo-normal sign
// tests.
#pragma once
#include <cmath>

#include "core/vec3.h"

namespace voxshell {

enum class TriFeature : unsigned char { kFace = 0, kVertA, kVertB, kVertC, kEdgeAB, kEdgeBC, kEdgeCA };

struct ClosestPoint {
  Vec3 point;
  double dist2;
  TriFeature feature;
};

inline ClosestPoint closest_on_segment(Vec3 p, Vec3 a, Vec3 b, TriFeature edge, TriFeature va,
                                       TriFeature vb) {
  const Vec3 ab = b - a;
  const double len2 = norm2(ab);
  double t = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
  if (t <= 0) return {a, norm2(p - a), va};
  if (t >= 1) return {b, norm2(p - b), vb};
  const Vec3 q = a + ab * t;
  return {q, norm2(p - q), edge};
}

inline ClosestPoint closest_on_degenerate(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  ClosestPoint best =
      closest_on_segment(p, a, b, TriFeature::kEdgeAB, TriFeature::kVertA, TriFeature::kVertB);
  ClosestPoint e = closest_on_segment(p, b, c, TriFeature::kEdgeBC, TriFeature::kVertB, TriFeature::kVertC);
  if (e.dist2 < best.dist2) best = e;
  e = closest_on_segment(p, c, a, TriFeature::kEdgeCA, TriFeature::kVertC, TriFeature::kVertA);
  if (e.dist2 < best.dist2) best = e;
  return best;
}

// degenerate: precomputed per triangle (|ab x ac|^2 tiny against |ab|^2 |ac|^2).
inline ClosestPoint closest_on_triangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c, bool degenerate) {
  if (degenerate) return closest_on_degenerate(p, a, b, c);
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {a, norm2(ap), TriFeature::kVertA};
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {b, norm2(bp), TriFeature::kVertB};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const Vec3 q = a + ab * (d1 / (d1 - d3));
    return {q, norm2(p - q), TriFeature::kEdgeAB};
  }
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {c, norm2(cp), TriFeature::kVertC};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const Vec3 q = a + ac * (d2 / (d2 - d6));
    return {q, norm2(p - q), TriFeature::kEdgeCA};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const Vec3 q = b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    return {q, norm2(p - q), TriFeature::kEdgeBC};
  }
  const double denom = va + vb + vc;
  if (!(denom > 0)) return closest_on_degenerate(p, a, b, c);
  const Vec3 q = a + ab * (vb / denom) + ac * (vc / denom);
  // Inside the face the plane distance is the accurate one (no cancellation through q).
  const Vec3 n = cross(ab, ac);
  const double h = dot(ap, n);
  return {q, h * h / norm2(n), TriFeature::kFace};
}

// A triangle prepared for many distance queries (the EDT's last pass: each voxel against its nearest surface
// voxel's triangle): the same regions as closest_on_triangle(), from two dot products a query with the other
// four derived from them (ab.bp = ab.ap - |ab|^2, ...), and the face distance by a multiplication. Equal to
// closest_on_triangle()'s dist2 within rounding (not bit for bit), and for a sliver within its width.
struct alignas(64) TriangleFrame {  // two cache lines
  Vec3 a, ab, ac, n;
  double ab2, ac2, abac;
  double inv_n2;  // 1 / |n|^2; -1 when degenerate (flagged, or no positive area): the edges decide
};

inline TriangleFrame triangle_frame(Vec3 a, Vec3 b, Vec3 c, bool degenerate) {
  TriangleFrame f;
  f.a = a;
  f.ab = b - a, f.ac = c - a, f.n = cross(f.ab, f.ac);
  f.ab2 = norm2(f.ab), f.ac2 = norm2(f.ac), f.abac = dot(f.ab, f.ac);
  // A sliver (an angle under about 1e-5) is taken by its edges: its region tests are within rounding of each
  // other, and the edges are within its width of the face.
  const double n2 = norm2(f.n);
  f.inv_n2 = degenerate || !(n2 > 1e-10 * f.ab2 * f.ac2) ? -1.0 : 1.0 / n2;
  return f;
}

inline double frame_dist2(const TriangleFrame& f, Vec3 p) {
  if (f.inv_n2 < 0) return closest_on_degenerate(p, f.a, f.a + f.ab, f.a + f.ac).dist2;
  const Vec3 ap = p - f.a;
  const double d1 = dot(f.ab, ap), d2 = dot(f.ac, ap);
  if (d1 <= 0 && d2 <= 0) return norm2(ap);
  const double d3 = d1 - f.ab2, d4 = d2 - f.abac;  // ab.bp, ac.bp
  if (d3 >= 0 && d4 <= d3) return norm2(ap - f.ab);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return norm2(ap - f.ab * (d1 / f.ab2));
  const double d5 = d1 - f.abac, d6 = d2 - f.ac2;  // ab.cp, ac.cp
  if (d6 >= 0 && d5 <= d6) return norm2(ap - f.ac);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return norm2(ap - f.ac * (d2 / f.ac2));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return norm2(ap - f.ab - (f.ac - f.ab) * t);
  }
  if (!(va + vb + vc > 0)) return closest_on_degenerate(p, f.a, f.a + f.ab, f.a + f.ac).dist2;
  const double h = dot(ap, f.n);
  return h * h * f.inv_n2;
}

// A triangle is treated as degenerate when its area is below 1e-14 of what its edges could span.
inline bool is_degenerate(Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 ab = b - a, ac = c - a;
  const double n2 = norm2(cross(ab, ac));
  return !(n2 > 1e-28 * norm2(ab) * norm2(ac)) || !(n2 > 0);
}

}  // namespace voxshell

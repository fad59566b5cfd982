// Bounding-volume hierarchy for nearest-triangle queries, built once and queried many times (read-only, so
// queries may run on any number of threads). A binary tree (median split on the longest centroid axis, at
// most 4 triangles a leaf) is collapsed into a 4-wide tree (Wald, Benthin and Boulos, "Getting rid of
// packets", 2008; Dammertz et al., "Shallow bounding volume hierarchies", 2008) whose child boxes are stored
// as float, rounded outwards, and tested four at a time. Queries visit the nearer children first and prune
// every box farther than the best distance so far, which a caller seeds with a hint (the neighbouring voxel's
// triangle) or a band limit. Box tests in float only prune (with a margin that covers float rounding); every
// distance returned is computed in double, so results equal a brute-force search exactly.
#pragma once
#include <cstdint>
#include <vector>

#include "core/point_triangle_distance.h"
#include "core/vec3.h"

namespace voxshell {

struct Triangle {
  Vec3 a, b, c;
  uint32_t source = 0;  // index of the mesh triangle it came from
  bool degenerate = false;
};

class TriangleBvh {
 public:
  static constexpr uint32_t kNone = 0xFFFFFFFFu;

  explicit TriangleBvh(std::vector<Triangle> triangles);

  struct Hit {
    double dist2;
    uint32_t triangle;  // index into triangles(), kNone when nothing is nearer than the limit
    Vec3 point;
    TriFeature feature;
  };

  // The nearest triangle to p among those strictly closer than sqrt(limit2), the lowest index among
  // equidistant ones. hint (or kNone) is tried first.
  Hit nearest(Vec3 p, double limit2, uint32_t hint = kNone) const;

  // The nearest triangles for up to sixteen points at once (bit l of active says whether p[l] counts), such
  // as the centers of a 4x2x2 block of voxels, in one traversal with float SIMD distances confirmed in
  // double: out[l] has the distance that nearest(p[l], limit2[l]) returns and, among equidistant triangles,
  // the one with the lowest index. hints (triangles near the block, e.g. the previous block's) are tried
  // first. Coordinates must be below 1e18 in magnitude (float squares). lanes: 0 picks the widest kernel the
  // CPU has (sixteen lanes with AVX-512); 8 makes two traversals of eight lanes each (points 0-7 and 8-15),
  // the kernel of other CPUs.
  void nearest_block(const Vec3* p, uint32_t active, const double* limit2, const uint32_t* hints,
                     int hint_count, Hit* out, int lanes = 0) const;
  // Whether nearest_block() has its sixteen-lane kernel on this CPU.
  static bool block_avx512();
  // The private parts that nearest_block()'s kernels read (defined with them, in closest_triangle_block.cpp).
  struct BlockAccess;

  const std::vector<Triangle>& triangles() const { return tris_; }

 private:
  struct BinaryNode {
    Vec3 lo, hi;
    uint32_t first_or_right;  // leaf: first triangle; inner: index of the right child (left is this + 1)
    uint32_t count;           // > 0 for a leaf
  };
  // Four children; an unused slot has an empty box (lo = +inf, hi = -inf), which is never visited.
  struct alignas(64) Node4 {
    float lo[3][4], hi[3][4];
    uint32_t child[4];  // kLeafBit | leaf index, else the index of an inner node
  };
  // Up to four triangles with float lower bounds for each: a bounding sphere and the supporting plane (unit
  // normal through the centroid; zero for a degenerate triangle).
  struct alignas(64) Leaf4 {
    float c[3][4], r[4], n[3][4];
    uint32_t first, count;
  };
  static constexpr uint32_t kLeafBit = 0x80000000u;
  static uint32_t binary_node_count(uint32_t n);
  void build(uint32_t begin, uint32_t end, uint32_t index, const std::vector<Vec3>& centroids,
             std::vector<uint32_t>& order, std::vector<BinaryNode>& nodes) const;
  uint32_t collapse(const std::vector<BinaryNode>& bin, uint32_t b);

  uint32_t make_leaf(const BinaryNode& b);
  // Per triangle, in float for nearest_block(): vertices, edges (v[k+1] - v[k]) with 1 / |edge|^2, the unit
  // normal, the inward edge normals in the plane, and a bounding sphere. inside_off = 1 turns off the face
  // region of a degenerate triangle.
  struct TriF {
    float v[3][3], e[3][3], m[3][3], n[3], il2[3], center[3], radius, inside_off;
  };
  void prepare_block_data();
  void nearest_lanes8(const Vec3* p, uint32_t active, const double* limit2, const uint32_t* hints,
                      int hint_count, Hit* out) const;
  void nearest_lanes16(const Vec3* p, uint32_t active, const double* limit2, const uint32_t* hints,
                       int hint_count, Hit* out) const;
  std::vector<TriF> tri_f_;

  std::vector<Triangle> tris_;
  std::vector<Node4> nodes_;
  std::vector<Leaf4> leaves_;
  double extent_ = 0;  // largest coordinate magnitude of any box: scales the float rounding margin
};

}  // namespace voxshell

// Geometric kernels against brute force and known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <deque>
#include <numeric>
#include <random>

#include "core/point_triangle_distance.h"
#include "test_util.h"
#include "voxelizer/chamfer_distance.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/euclidean_distance_transform.h"
#include "voxelizer/fast_winding_number.h"
#include "voxelizer/flood_fill.h"
#include "voxelizer/orient_faces.h"
#include "voxelizer/scan_convert.h"
#include "voxelizer/surface_voxel_distance.h"
#include "voxelizer/triangle_box_overlap.h"
#include "voxelizer/triangle_frame_batch.h"
#include "voxelizer/voxel_state.h"

namespace voxshell {
namespace {

TEST(TriangleBoxOverlap, KnownCases) {
  const Vec3 c{0.5, 0.5, 0.5}, h{0.5, 0.5, 0.5};
  EXPECT_TRUE(triangle_box_overlap(c, h, {0.2, 0.2, 0.5}, {0.8, 0.2, 0.5}, {0.5, 0.8, 0.5}));  // inside
  EXPECT_TRUE(triangle_box_overlap(c, h, {-5, -5, 0.5}, {5, -5, 0.5}, {0, 5, 0.5}));  // box inside triangle
  EXPECT_FALSE(triangle_box_overlap(c, h, {2, 2, 2}, {3, 2, 2}, {2, 3, 2}));
  EXPECT_TRUE(triangle_box_overlap(c, h, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}));  // touches a face: closed sets
  // Near miss across the box's diagonal: only an edge cross-product axis separates it.
  EXPECT_FALSE(triangle_box_overlap(c, h, {2.05, 0, 0.5}, {0, 2.05, 0.5}, {2.05, 2.05, 0.5}));
  EXPECT_TRUE(triangle_box_overlap(c, h, {1.95, 0, 0.5}, {0, 1.95, 0.5}, {2.05, 2.05, 0.5}));
  // Degenerate: a segment through the box, a point inside, a point outside.
  EXPECT_TRUE(triangle_box_overlap(c, h, {-1, 0.5, 0.5}, {2, 0.5, 0.5}, {0.5, 0.5, 0.5}));
  EXPECT_TRUE(triangle_box_overlap(c, h, {0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}));
  EXPECT_FALSE(triangle_box_overlap(c, h, {1.3, 0.3, 0.3}, {1.3, 0.3, 0.3}, {1.3, 0.3, 0.3}));
  EXPECT_FALSE(triangle_box_overlap(c, h, {-1, 1.6, 0.5}, {2, 1.6, 0.5}, {0.5, 1.6, 0.5}));
}

// Overlap is equivalent to distance(box center region) == 0; check against the closest-point distance from
// dense samples of the box: if a sample lies on the triangle's plane within the triangle we must see overlap.
TEST(TriangleBoxOverlap, AgreesWithDistanceToBox) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 2.5);
  int overlaps = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    const bool o = triangle_box_overlap({0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}, a, b, c);
    // Sample the triangle densely: any sample strictly inside the box proves overlap.
    bool sample_inside = false;
    for (int s = 0; s <= 40 && !sample_inside; ++s)
      for (int t = 0; s + t <= 40; ++t) {
        const Vec3 p = a + (b - a) * (s / 40.0) + (c - a) * (t / 40.0);
        if (p.x > 0 && p.x < 1 && p.y > 0 && p.y < 1 && p.z > 0 && p.z < 1) {
          sample_inside = true;
          break;
        }
      }
    if (sample_inside) {
      EXPECT_TRUE(o) << trial;
    }
    // And overlap means the box center region is within the triangle's reach: distance from the box to the
    // triangle is zero, so some box point has distance 0; check via distance from the closest point to the
    // box.
    if (o) {
      ++overlaps;
      // The closest point on the triangle to the box center is within the box's half-diagonal.
      const ClosestPoint cp = closest_on_triangle({0.5, 0.5, 0.5}, a, b, c, is_degenerate(a, b, c));
      EXPECT_LE(cp.dist2, 0.75 + 1e-12);
    }
  }
  EXPECT_GT(overlaps, 100);
}

TEST(PointTriangleDistance, MatchesDenseSampling) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    const Vec3 p{u(rng), u(rng), u(rng)};
    const ClosestPoint cp = closest_on_triangle(p, a, b, c, is_degenerate(a, b, c));
    double best = HUGE_VAL;
    const int n = 200;
    for (int s = 0; s <= n; ++s)
      for (int t = 0; s + t <= n; ++t)
        best = std::min(best, norm2(p - (a + (b - a) * (double(s) / n) + (c - a) * (double(t) / n))));
    EXPECT_LE(cp.dist2, best + 1e-12);
    // The closest point is on the triangle and at the stated distance.
    EXPECT_NEAR(norm2(p - cp.point), cp.dist2, 1e-9);
    EXPECT_GT(std::sqrt(cp.dist2), std::sqrt(best) - 0.05);
  }
}

TEST(PointTriangleDistance, DegenerateTrianglesGiveFiniteDistances) {
  const Vec3 p{0.3, 2, -1};
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{2, 0, 0};  // collinear
  for (bool flag : {false, true}) {
    const ClosestPoint s = closest_on_triangle(p, a, b, c, flag);
    EXPECT_TRUE(std::isfinite(s.dist2));
    EXPECT_NEAR(s.dist2, 5.0, 1e-12);  // distance to the x axis: sqrt(2^2 + 1^2)
    const ClosestPoint q = closest_on_triangle(p, a, a, a, flag);
    EXPECT_NEAR(q.dist2, norm2(p), 1e-12);
  }
  EXPECT_TRUE(is_degenerate(a, b, c));
  EXPECT_FALSE(is_degenerate(a, b, {0, 1, 0}));
}

// frame_dist2(): closest_on_triangle()'s squared distance within rounding, for points in every Voronoi region
// of ordinary, obtuse, sliver, collinear (flagged and not) and coincident triangles; for a sliver within its
// width.
TEST(PointTriangleDistance, FrameEqualsClosestPoint) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-3, 3);
  auto rand_vec = [&] { return Vec3{u(rng), u(rng), u(rng)}; };
  for (int t = 0; t < 400; ++t) {
    Vec3 a = rand_vec(), b = rand_vec(), c = rand_vec();
    double width = 0;  // how far the face may lie from the edges
    if (t % 10 == 1) c = a + (b - a) * 0.37 + Vec3{1e-9, 0, 0}, width = 1e-9;  // a sliver
    if (t % 10 == 2) c = a + (b - a) * 2.0;                                    // collinear
    if (t % 10 == 3) b = c = a;                                                // a point
    if (t % 10 == 4) c = a + (b - a) * 0.5 + Vec3{0, 0, 0.05};                 // obtuse
    const bool flagged = (t % 20 == 2 || t % 10 == 3) && is_degenerate(a, b, c);
    const TriangleFrame f = triangle_frame(a, b, c, flagged);
    for (int q = 0; q < 60; ++q) {
      Vec3 p = a + (b - a) * u(rng) + (c - a) * u(rng);  // in the plane, in any region
      if (q % 3 == 1) p = p + Vec3{0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
      if (q % 3 == 2) p = rand_vec() * 4.0;
      // The reference takes a degenerate triangle by its edges whether flagged or not (the scalar region
      // tests on an unflagged collinear triangle may stop at one of its edges).
      const double want = closest_on_triangle(p, a, b, c, flagged || is_degenerate(a, b, c)).dist2;
      const double got = frame_dist2(f, p);
      const double scale = 1 + norm2(p - a) + norm2(b - a) + norm2(c - a);
      ASSERT_NEAR(std::sqrt(got), std::sqrt(want), 1e-7 * std::sqrt(scale) + width)
          << "triangle " << t << " point " << q;
      ASSERT_GE(got, 0.0);
    }
  }
}

// frame_dist2_batch(): closest_on_triangle()'s squared distance within rounding, a different triangle in
// every lane (ordinary, obtuse, sliver, collinear and coincident ones mixed), for batches of every length up
// to 70 (partial groups of eight), with points in every region of their triangles, at grid-local coordinates
// up to a few hundred.
TEST(PointTriangleDistance, FrameBatchEqualsClosestPoint) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-3, 3);
  std::uniform_int_distribution<uint32_t> column(0, 400);
  auto rand_vec = [&] { return Vec3{u(rng), u(rng), u(rng)}; };
  std::printf("frame_dist2_batch: %s\n",
              frame_dist2_batch_avx512() ? "AVX-512, eight lanes" : "one at a time");
  for (uint32_t n = 1; n <= 70; ++n) {
    const double y = 100 + u(rng) * 30 + 0.5, z = 200 + u(rng) * 30 + 0.5;
    std::vector<TriangleFrame> frames(n);
    std::vector<Vec3> corners(3 * n);
    std::vector<uint32_t> x(n);
    std::vector<double> width(n, 0.0);
    std::vector<bool> flagged(n);
    for (uint32_t c = 0; c < n; ++c) {
      x[c] = column(rng);
      const Vec3 p{x[c] + 0.5, y, z};
      // Around the point: near it (every region), or scaled up (large triangles, as a CAD part's).
      const double scale = c % 5 == 0 ? 40.0 : 1.0;
      Vec3 a = p + rand_vec() * scale, b = p + rand_vec() * scale, d = p + rand_vec() * scale;
      if (c % 10 == 1) d = a + (b - a) * 0.37 + Vec3{1e-9, 0, 0}, width[c] = 1e-9;  // a sliver
      if (c % 10 == 2) d = a + (b - a) * 2.0;                                       // collinear
      if (c % 10 == 3) b = d = a;                                                   // a point
      if (c % 10 == 4) d = a + (b - a) * 0.5 + Vec3{0, 0, 0.05};                    // obtuse
      if (c % 10 == 6) d = p + (a - p) * -0.5 + (b - p) * -0.5;                     // p inside, in the plane
      flagged[c] = (c % 20 == 2 || c % 10 == 3) && is_degenerate(a, b, d);
      frames[c] = triangle_frame(a, b, d, flagged[c]);
      corners[3 * c] = a, corners[3 * c + 1] = b, corners[3 * c + 2] = d;
    }
    std::vector<const TriangleFrame*> ptrs(n);
    for (uint32_t c = 0; c < n; ++c) ptrs[c] = &frames[c];
    std::vector<double> got(n + 8, -7.0);
    frame_dist2_batch(ptrs.data(), x.data(), y, z, n, got.data());
    for (uint32_t c = 0; c < n; ++c) {
      const Vec3 p{x[c] + 0.5, y, z}, a = corners[3 * c], b = corners[3 * c + 1], d = corners[3 * c + 2];
      const double want = closest_on_triangle(p, a, b, d, flagged[c] || is_degenerate(a, b, d)).dist2;
      const double scale = 1 + norm2(p - a) + norm2(b - a) + norm2(d - a);
      ASSERT_NEAR(std::sqrt(got[c]), std::sqrt(want), 1e-7 * std::sqrt(scale) + width[c])
          << "batch " << n << " lane " << c;
    }
    for (uint32_t c = n; c < n + 8; ++c) ASSERT_EQ(got[c], -7.0) << "written past the batch";
  }
}

// The per-voxel test with set-up equals the plain separating-axis test: on random triangles (where ties are
// improbable) and on triangles with vertices on a half-voxel lattice (touching cases, computed exactly).
TEST(TriangleVoxelTest, EqualsSeparatingAxisTest) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 4);
  std::uniform_int_distribution<int> h(-2, 8);
  int overlaps = 0;
  for (int q = 0; q < 4000; ++q) {
    Vec3 v[3];
    for (auto& x : v)
      x = q % 2 ? Vec3{u(rng), u(rng), u(rng)} : Vec3{h(rng) * 0.5, h(rng) * 0.5, h(rng) * 0.5};
    if (q % 7 == 0) v[2] = v[1];  // a segment
    const TriangleVoxelTest test(v[0], v[1], v[2]);
    for (int k = -1; k <= 3; ++k)
      for (int j = -1; j <= 3; ++j)
        for (int i = -1; i <= 3; ++i) {
          // Only voxels that meet the bounding box are asked.
          const Vec3 lo = vmin(v[0], vmin(v[1], v[2])), hi = vmax(v[0], vmax(v[1], v[2]));
          if (i + 1 < lo.x || i > hi.x || j + 1 < lo.y || j > hi.y || k + 1 < lo.z || k > hi.z) continue;
          const bool want =
              triangle_box_overlap({i + 0.5, j + 0.5, k + 0.5}, {0.5, 0.5, 0.5}, v[0], v[1], v[2]);
          ASSERT_EQ(test.overlaps(i, j, k), want) << q << " " << i << " " << j << " " << k;
          overlaps += want;
        }
    // row(): whole rows at once (overlaps() asks a row of one voxel), against the same reference.
    const Vec3 lo = vmin(v[0], vmin(v[1], v[2])), hi = vmax(v[0], vmax(v[1], v[2]));
    for (int k = -1; k <= 3; ++k)
      for (int j = -1; j <= 3; ++j) {
        if (j + 1 < lo.y || j > hi.y || k + 1 < lo.z || k > hi.z) continue;
        const int i0 = std::max(-1, int(std::ceil(lo.x)) - 1), i1 = std::min(3, int(std::floor(hi.x)));
        std::vector<int> got, want;
        test.row(j, k, i0, i1, [&](int i) { got.push_back(i); });
        for (int i = i0; i <= i1; ++i)
          if (triangle_box_overlap({i + 0.5, j + 0.5, k + 0.5}, {0.5, 0.5, 0.5}, v[0], v[1], v[2]))
            want.push_back(i);
        ASSERT_EQ(got, want) << q << " row " << j << " " << k;
      }
  }
  EXPECT_GT(overlaps, 5000);
  // A face of the mesh's bounding box lies on a voxel face (x = 132) far from the origin: the contact must
  // hold (a triangle of hinge.stl at resolution 128, whose loss let the flood fill leak).
  const Vec3 a{93.600001441955513, 9.3366791017587278, 15.666380665313019};
  const Vec3 b{132, 9.3366791017587278, 15.666380665313019},
      c{93.600001441955513, 9.6831622430448405, 14.373286231448038};
  EXPECT_TRUE(TriangleVoxelTest(a, b, c).overlaps(132, 9, 15));
  EXPECT_TRUE(triangle_box_overlap({132.5, 9.5, 15.5}, {0.5, 0.5, 0.5}, a, b, c));
}

TEST(TriangleBvh, NearestEqualsBruteForce) {
  const TriangleMesh m = test::make_icosphere({0.1, -0.2, 0.3}, 3.0, 3);
  std::vector<Triangle> tris;
  for (auto& t : m.triangles)
    tris.push_back({m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], uint32_t(tris.size()), false});
  const std::vector<Triangle> copy = tris;
  const TriangleBvh bvh(std::move(tris));
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int q = 0; q < 2000; ++q) {
    const Vec3 p{u(rng), u(rng), u(rng)};
    double best = HUGE_VAL;
    for (const auto& t : copy) best = std::min(best, closest_on_triangle(p, t.a, t.b, t.c, false).dist2);
    const auto hit = bvh.nearest(p, HUGE_VAL, q % 7 == 0 ? 3u : TriangleBvh::kNone);
    ASSERT_NE(hit.triangle, TriangleBvh::kNone);
    EXPECT_EQ(hit.dist2, best);
    // With a limit below the answer nothing is found.
    EXPECT_EQ(bvh.nearest(p, best * 0.99).triangle, TriangleBvh::kNone);
  }
}

// Triangles that stress nearest-triangle searches, at grid-like coordinates (20..60): an icosphere (whose
// center is equidistant from every triangle), slivers, a zero-area triangle and duplicates, and a 96-sided
// prism around the axis x = y = 25.5 (points on the axis are equidistant from its 192 side triangles).
std::vector<Triangle> hard_triangles() {
  TriangleMesh m = test::make_icosphere({40.3, 61.7, 35.2}, 12.0, 3);
  const size_t nv = m.vertices.size();
  m.vertices.push_back({30, 50, 30});
  m.vertices.push_back({50, 50.000001, 30});
  m.vertices.push_back({40, 50, 30.0000001});  // a sliver
  m.vertices.push_back({45, 45, 45});
  m.triangles.push_back({uint32_t(nv), uint32_t(nv + 1), uint32_t(nv + 2)});
  m.triangles.push_back({uint32_t(nv + 3), uint32_t(nv + 3), uint32_t(nv + 3)});  // a point
  m.triangles.push_back({uint32_t(nv), uint32_t(nv + 1), uint32_t(nv + 1)});      // a segment
  m.triangles.push_back(m.triangles[5]);                                          // a duplicate
  const uint32_t base_v = uint32_t(m.vertices.size());
  for (int s = 0; s < 96; ++s) {
    const double a = 2 * M_PI * s / 96;
    m.vertices.push_back({25.5 + 5 * std::cos(a), 25.5 + 5 * std::sin(a), 20});
    m.vertices.push_back({25.5 + 5 * std::cos(a), 25.5 + 5 * std::sin(a), 31});
  }
  for (uint32_t s = 0; s < 96; ++s) {
    const uint32_t a0 = base_v + 2 * s, a1 = a0 + 1, b0 = base_v + 2 * ((s + 1) % 96), b1 = b0 + 1;
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
  }
  std::vector<Triangle> tris;
  for (auto& t : m.triangles) {
    Triangle tri{m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], uint32_t(tris.size()), false};
    tri.degenerate = is_degenerate(tri.a, tri.b, tri.c);
    tris.push_back(tri);
  }
  return tris;
}

// The lowest-index nearest triangle to p strictly within sqrt(limit2), by brute force.
std::pair<uint32_t, double> brute_nearest(const std::vector<Triangle>& tris, Vec3 p, double limit2) {
  double best = limit2;
  uint32_t best_t = TriangleBvh::kNone;
  for (uint32_t t = 0; t < tris.size(); ++t) {
    const double d2 = closest_on_triangle(p, tris[t].a, tris[t].b, tris[t].c, tris[t].degenerate).dist2;
    if (d2 < best) best = d2, best_t = t;
  }
  return {best_t, best};
}

// The block query must give exactly the brute-force distance (and the lowest-index triangle among equals) for
// every active lane, including where candidate lists overflow into the scalar fallback: with the widest
// kernel this CPU has and with the eight-lane kernel of other CPUs.
TEST(TriangleBvh, BlockQueryEqualsBruteForce) {
  std::vector<Triangle> tris = hard_triangles();
  const TriangleBvh bvh(std::move(tris));
  const auto& sorted = bvh.triangles();
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(20, 60);
  std::uniform_int_distribution<int> coin(0, 3);
  int checked = 0;
  for (int q = 0; q < 3000; ++q) {
    // A 4x2x2 block of voxel centers; every fifth block sits at the sphere's center, every seventh on the
    // prism's axis.
    Vec3 base{std::floor(u(rng)) + 0.5, std::floor(u(rng)) + 0.5, std::floor(u(rng)) + 0.5};
    if (q % 5 == 0) base = {39.5, 61.5, 34.5};
    if (q % 7 == 0) base = {25.5, 25.5, 17.5};
    Vec3 p[16];
    double lim2[16];
    uint32_t active = 0;
    for (int l = 0; l < 16; ++l) {
      const Vec3 cube{double((l & 1) + 2 * (l >> 3)), double(l >> 1 & 1), double(l >> 2 & 1)};
      p[l] = base + (q % 7 == 0 ? Vec3{0, 0, double(l)} : cube);
      lim2[l] = coin(rng) == 0 ? 9.0 : HUGE_VAL;  // some lanes have a band limit of 3
      if (coin(rng) != 0) active |= 1u << l;
    }
    if (q % 11 == 0) active &= 0xFFu;  // half a block, as at the end of a row
    const uint32_t hints[2] = {uint32_t(q % sorted.size()), 7};
    for (int lanes : {0, 8}) {
      TriangleBvh::Hit out[16];
      bvh.nearest_block(p, active, lim2, hints, q % 3, out, lanes);
      for (int l = 0; l < 16; ++l) {
        if (!(active >> l & 1)) continue;
        const auto [best_t, best] = brute_nearest(sorted, p[l], lim2[l]);
        ASSERT_EQ(out[l].triangle, best_t) << "block " << q << " lane " << l << " kernel " << lanes;
        ASSERT_EQ(out[l].dist2, best);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 40000);
  if (!TriangleBvh::block_avx512())
    GTEST_LOG_(INFO) << "no AVX-512 here: both runs used the eight-lane kernel";
}

// Scattering triangles over the surface voxels gives, for every surface voxel from scan conversion, exactly
// the brute-force nearest triangle (the lowest index among equals, so ties at the icosphere's and prism's
// equidistant centers are tested); voxels called surface that no triangle touches go to the tree, given or
// built on demand.
TEST(SurfaceVoxelDistance, EqualsBruteForce) {
  const std::vector<Triangle> tris = hard_triangles();
  GridSpec g;
  g.nx = 70, g.ny = 80, g.nz = 64;
  g.voxel_size = 1;
  VoxelStates state(g.count(), kOpen);
  Progress progress(nullptr);
  ASSERT_TRUE(scan_convert(g, tris, state, nullptr, progress).ok());
  // Far from every triangle: the fallback.
  for (uint32_t k : {2u, 5u, 60u}) state[g.index(3, 4, k)] = kSurface;
  const size_t rows = size_t(g.ny) * g.nz;
  std::vector<size_t> row_start(rows + 1, 0);
  std::vector<uint64_t> seeds;
  for (size_t row = 0; row < rows; ++row) {
    for (uint32_t i = 0; i < g.nx; ++i)
      if (state[row * g.nx + i] == kSurface) seeds.push_back(row * g.nx + i);
    row_start[row + 1] = seeds.size();
  }
  ASSERT_GT(seeds.size(), 2000u);
  const TriangleBvh bvh(tris);
  for (bool with_tree : {false, true}) {
    const std::vector<Triangle>& prims = with_tree ? bvh.triangles() : tris;
    const auto hits =
        surface_voxel_distance(g, prims, with_tree ? &bvh : nullptr, seeds, row_start, progress);
    ASSERT_EQ(hits.size(), seeds.size());
    for (size_t s = 0; s < seeds.size(); ++s) {
      const Vec3 p = g.corner_local(seeds[s]) + Vec3{0.5, 0.5, 0.5};
      const auto [best_t, best] = brute_nearest(prims, p, HUGE_VAL);
      ASSERT_EQ(hits[s].dist2, best) << "seed " << s;
      const bool fallback =
          best > 0.75 + 1e-9;  // squared distance beyond sqrt(3)/2: only the three far voxels
      if (!fallback || with_tree) {
        ASSERT_EQ(hits[s].triangle, best_t) << "seed " << s;
      }
      const ClosestPoint cp =
          closest_on_triangle(p, prims[hits[s].triangle].a, prims[hits[s].triangle].b,
                              prims[hits[s].triangle].c, prims[hits[s].triangle].degenerate);
      EXPECT_EQ(cp.dist2, hits[s].dist2);
      EXPECT_EQ(cp.feature, hits[s].feature);
    }
  }
}

TEST(FastWindingNumber, InsideOneOutsideZeroAndCloseToExact) {
  const TriangleMesh m = test::make_icosphere({0, 0, 0}, 1.0, 4);
  const FastWindingNumber w(m.vertices, m.triangles);
  // The far field is approximate (a few percent at beta = 2), the near field exact.
  EXPECT_NEAR(w.exact({0, 0, 0}), 1.0, 1e-12);
  EXPECT_NEAR(w({0, 0, 0}), 1.0, 0.05);
  EXPECT_NEAR(w({3, 0, 0}), 0.0, 0.01);
  EXPECT_NEAR(w({0.99, 0, 0}), 1.0, 0.05);
  EXPECT_NEAR(w({1.02, 0, 0}), 0.0, 0.05);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p{u(rng), u(rng), u(rng)};
    const double e = w.exact(p);
    EXPECT_NEAR(w(p), e, 0.05);
    if (std::fabs(norm(p) - 1.0) > 0.01) {
      EXPECT_EQ(w(p) >= 0.5, e >= 0.5);
    }
  }
  // A larger beta is more exact.
  const FastWindingNumber w6(m.vertices, m.triangles, 6.0);
  EXPECT_LT(std::fabs(w6({0, 0, 0}) - 1.0), std::fabs(w({0, 0, 0}) - 1.0));
  // A box with one face missing: 5/6 of the solid angle seen from the center.
  TriangleMesh open = test::make_box({-1, -1, -1}, {1, 1, 1});
  open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 2);
  const FastWindingNumber wo(open.vertices, open.triangles);
  EXPECT_NEAR(wo.exact({0, 0, 0}), 5.0 / 6.0, 1e-12);
  EXPECT_NEAR(wo({0, 0, 0}), 5.0 / 6.0, 0.01);
}

// The two-step fill (row ends, then span fill from seeds) against a plain 6-connected breadth-first search
// from the border, on random grids: noise at several densities (many small pockets, corridors and cavities)
// and a hollow box with a hole through it.
TEST(FloodFill, EqualsBreadthFirstSearch) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 12; ++trial) {
    GridSpec g;
    g.nx = 7 + trial * 3, g.ny = 9 + trial, g.nz = 5 + 2 * trial;
    g.voxel_size = 1;
    const size_t n = g.count();
    VoxelStates state(n, kOpen);
    std::bernoulli_distribution wall(0.08 + 0.05 * (trial % 6));
    for (auto& s : state) s = wall(rng) ? kSurface : kOpen;
    if (trial % 3 == 0) {
      // A hollow box: its inside is open but unreachable, unless the hole is cut (every other such trial).
      for (uint32_t k = 1; k + 1 < g.nz; ++k)
        for (uint32_t j = 1; j + 1 < g.ny; ++j)
          for (uint32_t i = 1; i + 1 < g.nx; ++i) {
            const bool shell = i == 1 || j == 1 || k == 1 || i + 2 == g.nx || j + 2 == g.ny || k + 2 == g.nz;
            state[g.index(i, j, k)] = shell ? kSurface : kOpen;
          }
      if (trial % 2 == 0) state[g.index(1, g.ny / 2, g.nz / 2)] = kOpen;
    }
    VoxelStates expect = state;
    std::deque<size_t> queue;
    for (uint32_t k = 0; k < g.nz; ++k)
      for (uint32_t j = 0; j < g.ny; ++j)
        for (uint32_t i = 0; i < g.nx; ++i) {
          const bool border = i == 0 || j == 0 || k == 0 || i + 1 == g.nx || j + 1 == g.ny || k + 1 == g.nz;
          const size_t v = g.index(i, j, k);
          if (border && expect[v] == kOpen) expect[v] = kExterior, queue.push_back(v);
        }
    while (!queue.empty()) {
      const size_t v = queue.front();
      queue.pop_front();
      const Vec3 c = g.corner_local(v);
      const int64_t p[3] = {int64_t(c.x), int64_t(c.y), int64_t(c.z)};
      const int64_t dims[3] = {g.nx, g.ny, g.nz};
      for (int a = 0; a < 3; ++a)
        for (int d = -1; d <= 1; d += 2) {
          int64_t q[3] = {p[0], p[1], p[2]};
          q[a] += d;
          if (q[a] < 0 || q[a] >= dims[a]) continue;
          const size_t w = g.index(uint32_t(q[0]), uint32_t(q[1]), uint32_t(q[2]));
          if (expect[w] == kOpen) expect[w] = kExterior, queue.push_back(w);
        }
    }
    std::vector<RowSpan> solid;
    const uint64_t filled = flood_fill_exterior(g, state, &solid);
    ASSERT_EQ(state, expect) << "trial " << trial;
    EXPECT_EQ(filled, uint64_t(std::count(expect.begin(), expect.end(), uint8_t(kExterior))));
    // Each row's span holds exactly its first to last voxel that is not exterior.
    ASSERT_EQ(solid.size(), size_t(g.ny) * g.nz);
    for (size_t row = 0; row < solid.size(); ++row) {
      int lo = int(g.nx), hi = 0;
      for (int i = 0; i < int(g.nx); ++i)
        if (expect[row * g.nx + size_t(i)] != kExterior) lo = std::min(lo, i), hi = i + 1;
      if (lo < hi) {
        ASSERT_EQ(solid[row].lo, lo) << trial << " " << row;
        ASSERT_EQ(solid[row].hi, hi) << trial << " " << row;
      } else {
        ASSERT_GE(solid[row].lo, solid[row].hi) << trial << " " << row;
      }
    }
    // surface_seeds() and solid_row_spans() read only those spans and give what a whole scan gives.
    std::vector<uint64_t> seeds_all, seeds_spans;
    std::vector<size_t> start_all, start_spans;
    surface_seeds(g, state, seeds_all, start_all);
    surface_seeds(g, state, seeds_spans, start_spans, &solid);
    EXPECT_EQ(seeds_all, seeds_spans);
    EXPECT_EQ(start_all, start_spans);
    for (int w : {0, 1, 3}) {
      const auto a = solid_row_spans(g, state, w), b = solid_row_spans(g, state, w, &solid);
      ASSERT_EQ(a.size(), b.size());
      for (size_t row = 0; row < a.size(); ++row) {
        ASSERT_EQ(a[row].lo, b[row].lo) << trial << " " << w << " " << row;
        ASSERT_EQ(a[row].hi, b[row].hi) << trial << " " << w << " " << row;
      }
    }
  }
}

// first_not() / last_not_end() against the byte loops they replace, at every offset of random rows.
TEST(VoxelStates, FirstAndLastNotEqualScalarScans) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + int(rng() % 70);
    std::vector<uint8_t> row(size_t(n), kExterior);
    const int marks = int(rng() % 3);
    for (int m = 0; m < marks; ++m) row[rng() % size_t(n)] = uint8_t(rng() % 2);
    for (int lo = 0; lo <= n; ++lo) {
      int a = lo;
      while (a < n && row[size_t(a)] == kExterior) ++a;
      ASSERT_EQ(first_not(row.data(), lo, n, kExterior), a) << trial << " " << lo;
      int b = n;
      while (b > lo && row[size_t(b) - 1] == kExterior) --b;
      ASSERT_EQ(last_not_end(row.data(), lo, n, kExterior), b) << trial << " " << lo;
    }
  }
}

// grow_row_spans(): each row's span the union of the spans of the rows within w (Chebyshev, in j and k),
// widened by w along x and clamped to the row, against a brute-force loop over the square of rows.
TEST(VoxelStates, GrownRowSpansAreTheUnionOverTheSquare) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    GridSpec g;
    g.nx = 1 + uint32_t(rng() % 40), g.ny = 1 + uint32_t(rng() % 9), g.nz = 1 + uint32_t(rng() % 9);
    g.voxel_size = 1;
    std::vector<RowSpan> in(size_t(g.ny) * g.nz);
    for (RowSpan& sp : in) {
      const int a = int(rng() % (g.nx + 1)), b = int(rng() % (g.nx + 1));
      sp = rng() % 3 == 0 ? RowSpan{int(g.nx), 0} : RowSpan{std::min(a, b), std::max(a, b)};
    }
    for (int w : {0, 1, 2, 5}) {
      const std::vector<RowSpan> out = grow_row_spans(g, in, w);
      for (int k = 0; k < int(g.nz); ++k)
        for (int j = 0; j < int(g.ny); ++j) {
          int lo = int(g.nx), hi = 0;
          for (int kk = std::max(0, k - w); kk <= std::min(int(g.nz) - 1, k + w); ++kk)
            for (int jj = std::max(0, j - w); jj <= std::min(int(g.ny) - 1, j + w); ++jj) {
              const RowSpan& o = in[size_t(jj) + size_t(kk) * g.ny];
              if (o.lo < o.hi) lo = std::min(lo, o.lo), hi = std::max(hi, o.hi);
            }
          const RowSpan want =
              lo < hi ? RowSpan{std::max(0, lo - w), std::min(int(g.nx), hi + w)} : RowSpan{0, 0};
          const RowSpan& got = out[size_t(j) + size_t(k) * g.ny];
          ASSERT_EQ(got.lo, want.lo) << trial << " " << w << " " << j << " " << k;
          ASSERT_EQ(got.hi, want.hi) << trial << " " << w << " " << j << " " << k;
        }
    }
  }
}

// surface_seeds(): the surface voxels in raster order, each row's in its range, on grids with none, few and
// many; count_equal() against a count.
TEST(VoxelStates, SurfaceSeedsAreTheSurfaceVoxelsInOrder) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 6; ++trial) {
    GridSpec g;
    g.nx = 70 + uint32_t(trial), g.ny = 5 + uint32_t(trial), g.nz = 3 + uint32_t(trial);
    g.voxel_size = 1;
    VoxelStates state(g.count());
    for (auto& v : state)
      v = uint8_t(rng() % 100 < uint32_t(trial * 10) ? kSurface : rng() % 2 ? kOpen : kExterior);
    std::vector<uint64_t> seeds, expected;
    std::vector<size_t> row_start;
    surface_seeds(g, state, seeds, row_start);
    for (size_t v = 0; v < state.size(); ++v)
      if (state[v] == kSurface) expected.push_back(v);
    ASSERT_EQ(seeds, expected) << trial;
    ASSERT_EQ(row_start.size(), size_t(g.ny) * g.nz + 1);
    for (size_t row = 0; row + 1 < row_start.size(); ++row) {
      const size_t n = size_t(std::count(state.begin() + ptrdiff_t(row * g.nx),
                                         state.begin() + ptrdiff_t((row + 1) * g.nx), uint8_t(kSurface)));
      ASSERT_EQ(row_start[row + 1] - row_start[row], n) << trial << " " << row;
      ASSERT_EQ(count_equal(state.data() + row * g.nx, g.nx, kSurface), n);
      for (size_t q = row_start[row]; q < row_start[row + 1]; ++q) ASSERT_EQ(seeds[q] / g.nx, row);
    }
  }
}

// edt_nearest_seed(): every voxel's nearest seed at the brute-force squared distance, with and without caps
// (within the cap exact, beyond it no seed nearer than the cap), on grids with few, many and no seeds.
// chamfer_propagate(): the same bytes as the passes written out voxel by voxel (Borgefors 1996: in raster
// order each voxel of the spans takes the minimum over its causal neighbours in the grid plus their weights,
// then the mirror pass), for both masks, on grids small enough that spans touch the grid's faces (where rows
// lose neighbours), with and without spans, and with more threads than slices.
TEST(ChamferDistance, EqualsVoxelByVoxelPasses) {
  // The masks written out here again, not taken from chamfer_distance.cpp: the reference must not share the
  // code (or a mistake in the weights) that it checks.
  struct Off {
    int di, dj, dk;
    float w;
  };
  auto offsets = [](ChamferMask mask) {
    std::vector<Off> out;
    const int r = mask == ChamferMask::kChamfer345 ? 1 : 2;
    for (int dk = -r; dk <= 0; ++dk)
      for (int dj = -r; dj <= r; ++dj)
        for (int di = -r; di <= r; ++di) {
          if (dk == 0 && (dj > 0 || (dj == 0 && di >= 0))) continue;
          const int a = std::abs(di), b = std::abs(dj), c = std::abs(dk), n = a + b + c;
          if (mask == ChamferMask::kChamfer345)
            out.push_back({di, dj, dk, n == 1 ? 1.0f : (n == 2 ? 4.0f / 3.0f : 5.0f / 3.0f)});
          else if (std::gcd(std::gcd(a, b), c) == 1)
            out.push_back({di, dj, dk, float(std::sqrt(double(a * a + b * b + c * c)))});
        }
    return out;
  };
  std::mt19937 rng(8);
  for (int trial = 0; trial < 60; ++trial) {
    GridSpec g;
    g.nx = 1 + uint32_t(rng() % 45), g.ny = 1 + uint32_t(rng() % 9), g.nz = 1 + uint32_t(rng() % 9);
    g.voxel_size = 1;
    const size_t n = g.count();
    std::vector<float> start(n, HUGE_VALF);
    for (int s = 0, seeds = 1 + int(rng() % 12); s < seeds; ++s)
      start[rng() % n] = float(rng() % 1000) / 997.0f;
    std::vector<RowSpan> spans(size_t(g.ny) * g.nz);
    for (RowSpan& sp : spans) {
      const int a = int(rng() % (g.nx + 1)), b = int(rng() % (g.nx + 1));
      sp = rng() % 3 ? RowSpan{std::min(a, b), std::max(a, b)} : RowSpan{0, int(g.nx)};
    }
    for (ChamferMask mask : {ChamferMask::kChamfer345, ChamferMask::kChamfer5x5x5})
      for (bool use_spans : {false, true}) {
        std::vector<float> want = start, got = start;
        const std::vector<Off> offs = offsets(mask);
        for (int forward = 1; forward >= 0; --forward)
          for (size_t step = 0; step < n; ++step) {
            const size_t v = forward ? step : n - 1 - step;
            const int i = int(v % g.nx), j = int(v / g.nx % g.ny), k = int(v / g.nx / g.ny);
            if (use_spans && !spans[size_t(j) + size_t(k) * g.ny].contains(i)) continue;
            for (const Off& o : offs) {
              const int s = forward ? 1 : -1, a = i + s * o.di, b = j + s * o.dj, c = k + s * o.dk;
              if (a < 0 || b < 0 || c < 0 || a >= int(g.nx) || b >= int(g.ny) || c >= int(g.nz)) continue;
              want[v] = std::min(want[v], want[g.index(uint32_t(a), uint32_t(b), uint32_t(c))] + o.w);
            }
          }
        chamfer_propagate(g, got.data(), mask, use_spans ? &spans : nullptr);
        ASSERT_EQ(std::memcmp(want.data(), got.data(), n * sizeof(float)), 0)
            << "trial " << trial << " mask " << int(mask) << " spans " << use_spans;
      }
  }
}

TEST(EuclideanDistanceTransform, NearestSeedEqualsBruteForce) {
  std::mt19937 rng(5);
  // Trials 10 to 13: long lines with one or two seeds: rows (10, 11) and columns (12), where the windows (128
  // voxels) cannot reach every voxel's nearest seed and lines take the envelope instead, and z-lines (13).
  for (int trial = 0; trial < 14; ++trial) {
    GridSpec g;
    g.nx = trial == 8 ? 70 : 5 + uint32_t(trial * 3), g.ny = 4 + uint32_t(trial * 2),
    g.nz = 3 + uint32_t(trial);
    if (trial >= 10) g.nx = 150 + 90 * uint32_t(trial - 10), g.ny = 4, g.nz = 3;
    if (trial == 12) g.nx = 37, g.ny = 300, g.nz = 3;
    if (trial == 13) g.nx = 5, g.ny = 3, g.nz = 160;
    g.voxel_size = 1;
    const size_t n = g.count();
    std::bernoulli_distribution pick(trial == 0 || trial >= 10 ? 0.0 : 0.004 * trial * trial);
    std::vector<uint64_t> seeds;
    std::vector<size_t> row_start(size_t(g.ny) * g.nz + 1, 0);
    for (size_t v = 0; v < n; ++v)
      if (pick(rng) || ((trial == 9 || trial >= 10) && v == n / 2) || (trial == 11 && v == n / 2 + 100)) {
        seeds.push_back(v);
        ++row_start[v / g.nx + 1];
      }
    for (size_t r = 1; r < row_start.size(); ++r) row_start[r] += row_start[r - 1];
    const std::vector<int64_t> global_caps =
        trial >= 10 ? std::vector<int64_t>{kEdtInf, 9, 20000} : std::vector<int64_t>{kEdtInf, 2, 9, 200};
    for (int64_t cap : global_caps) {
      std::vector<uint32_t> words(n);
      std::vector<uint32_t> nearest(n, 7u);
      std::vector<int64_t> d2(n, -1);
      EdtLastPass last;
      // Voxel caps: most ask for less than the global cap, and rows mix up to six different caps.
      std::vector<int> finished(n, 0);
      auto voxel_cap = [&](uint32_t i, uint32_t j, uint32_t k) {
        const int64_t mix[6] = {0, 1, 4, cap / 2, kEdtInf, 9};
        return trial % 2 ? mix[(i * 7 + j * 3 + k) % 6] : ((i + j + k) % 3 ? kEdtInf : cap / 2);
      };
      last.caps = [&](const EdtRow& r, int64_t* caps) {
        EXPECT_EQ(r.lo, 0u);
        EXPECT_EQ(r.hi, g.nx);
        for (uint32_t i = r.lo; i < r.hi; ++i) caps[i - r.lo] = voxel_cap(i, r.j, r.k);
      };
      last.finish = [&](const EdtRow& r, const uint32_t* s, const int64_t* d) {
        for (uint32_t i = r.lo; i < r.hi; ++i) {
          const size_t v = g.index(i, r.j, r.k);
          nearest[v] = s[i - r.lo], d2[v] = d[i - r.lo], ++finished[v];
        }
      };
      edt_nearest_seed(g, seeds, row_start, cap, reinterpret_cast<AliasU32*>(words.data()), last);
      for (uint32_t k = 0; k < g.nz; ++k)
        for (uint32_t j = 0; j < g.ny; ++j)
          for (uint32_t i = 0; i < g.nx; ++i) {
            const size_t v = g.index(i, j, k);
            ASSERT_EQ(finished[v], 1) << "trial " << trial << " voxel " << v;
            int64_t best = kEdtInf;
            for (uint64_t s : seeds) {
              const Vec3 c = g.corner_local(s);
              const int64_t dx = int64_t(c.x) - i, dy = int64_t(c.y) - j, dz = int64_t(c.z) - k;
              best = std::min(best, dx * dx + dy * dy + dz * dz);
            }
            const int64_t line_cap = std::min(cap, voxel_cap(i, j, k));
            if (seeds.empty()) {
              ASSERT_EQ(nearest[v], kNoSeed);
            } else if (best <= line_cap) {
              ASSERT_NE(nearest[v], kNoSeed) << trial << " " << v;
              const Vec3 c = g.corner_local(seeds[nearest[v]]);
              const int64_t dx = int64_t(c.x) - i, dy = int64_t(c.y) - j, dz = int64_t(c.z) - k;
              ASSERT_EQ(dx * dx + dy * dy + dz * dz, best)
                  << "trial " << trial << " voxel " << v << " cap " << cap;
              ASSERT_EQ(d2[v], best);
            } else if (nearest[v] != kNoSeed) {
              ASSERT_GT(d2[v], line_cap) << "trial " << trial << " voxel " << v;
            }
          }
    }
  }
}

// edt_nearest_seed() over a region: words outside it untouched, every voxel in it handed to the last pass
// once, and every voxel whose nearer voxels all lie in the region (the contract) at its brute-force nearest
// distance.
TEST(EuclideanDistanceTransform, RegionHoldsTheBallsItNeeds) {
  std::mt19937 rng(11);
  size_t checked = 0, skipped = 0;
  for (int trial = 0; trial < 8; ++trial) {
    GridSpec g;
    g.nx = trial == 7 ? 67 : 9 + uint32_t(trial * 2), g.ny = 7 + uint32_t(trial), g.nz = 6 + uint32_t(trial);
    g.voxel_size = 1;
    const size_t n = g.count(), rows = size_t(g.ny) * g.nz;
    std::bernoulli_distribution pick(0.02), empty(0.2);
    std::uniform_int_distribution<int> widen(0, 4);
    std::vector<uint64_t> seeds;
    std::vector<size_t> row_start(rows + 1, 0);
    std::vector<RowSpan> region(rows);
    for (size_t row = 0; row < rows; ++row) {
      int lo = int(g.nx), hi = 0;
      for (uint32_t i = 0; i < g.nx; ++i)
        if (pick(rng)) {
          seeds.push_back(row * g.nx + i);
          ++row_start[row + 1];
          lo = std::min(lo, int(i)), hi = int(i) + 1;
        }
      if (lo >= hi) {
        if (empty(rng)) {
          region[row] = {0, 0};
          continue;
        }
        lo = hi = int(g.nx) / 2;
      }
      region[row] = {std::max(0, lo - widen(rng)), std::min(int(g.nx), hi + widen(rng))};
    }
    for (size_t r = 1; r < row_start.size(); ++r) row_start[r] += row_start[r - 1];
    auto in = [&](uint32_t i, uint32_t j, uint32_t k) {
      return region[j + size_t(k) * g.ny].contains(int(i));
    };
    constexpr uint32_t kUntouched = 0xDEADBEEFu;
    std::vector<uint32_t> words(n, kUntouched), nearest(n, kUntouched);
    std::vector<int> finished(n, 0);
    EdtLastPass last;
    last.caps = [&](const EdtRow& r, int64_t* caps) { std::fill(caps, caps + (r.hi - r.lo), kEdtInf); };
    last.finish = [&](const EdtRow& r, const uint32_t* s, const int64_t*) {
      const RowSpan sp = region[r.j + size_t(r.k) * g.ny];
      EXPECT_EQ(int(r.lo), sp.lo);
      EXPECT_EQ(int(r.hi), sp.hi);
      for (uint32_t i = r.lo; i < r.hi; ++i) {
        const size_t v = g.index(i, r.j, r.k);
        nearest[v] = s[i - r.lo];
        ++finished[v];
      }
    };
    edt_nearest_seed(g, seeds, row_start, kEdtInf, reinterpret_cast<AliasU32*>(words.data()), last, &region);
    for (uint32_t k = 0; k < g.nz; ++k)
      for (uint32_t j = 0; j < g.ny; ++j)
        for (uint32_t i = 0; i < g.nx; ++i) {
          const size_t v = g.index(i, j, k);
          if (!in(i, j, k)) {
            ASSERT_EQ(words[v], kUntouched) << "trial " << trial << " voxel " << v;
            continue;
          }
          ASSERT_EQ(finished[v], 1) << "trial " << trial << " voxel " << v;
          auto d2_to = [&](size_t w) {
            const Vec3 c = g.corner_local(w);
            const int64_t dx = int64_t(c.x) - i, dy = int64_t(c.y) - j, dz = int64_t(c.z) - k;
            return dx * dx + dy * dy + dz * dz;
          };
          int64_t best = kEdtInf;
          for (uint64_t s : seeds) best = std::min(best, d2_to(s));
          // Whether every voxel nearer than the nearest seed is in the region.
          bool ball_in = best != kEdtInf;
          const int r = ball_in ? int(std::ceil(std::sqrt(double(best)))) : 0;
          for (int z = std::max(0, int(k) - r); ball_in && z <= std::min(int(g.nz) - 1, int(k) + r); ++z)
            for (int y = std::max(0, int(j) - r); ball_in && y <= std::min(int(g.ny) - 1, int(j) + r); ++y)
              for (int x = std::max(0, int(i) - r); ball_in && x <= std::min(int(g.nx) - 1, int(i) + r); ++x)
                ball_in = d2_to(g.index(x, y, z)) >= best || in(x, y, z);
          if (!ball_in) {
            ++skipped;
            continue;
          }
          ++checked;
          ASSERT_NE(nearest[v], kNoSeed) << "trial " << trial << " voxel " << v;
          ASSERT_EQ(d2_to(seeds[nearest[v]]), best) << "trial " << trial << " voxel " << v;
        }
  }
  EXPECT_GT(checked, 500u);
  EXPECT_GT(skipped, 100u);
}

// orient_faces(): the faces that disagree with their neighbours, and a closed component turned outward.
TEST(OrientFaces, FlipsTheMinorityAndTurnsClosedMeshesOutward) {
  const TriangleMesh cube = test::make_box({0, 0, 0}, {1, 1, 1});
  auto flips_of = [](const TriangleMesh& m) { return orient_faces(m.vertices, m.triangles); };
  auto flipped = [](TriangleMesh m, std::initializer_list<size_t> faces) {
    for (size_t t : faces) std::swap(m.triangles[t][1], m.triangles[t][2]);
    return m;
  };
  EXPECT_EQ(flips_of(cube).flips, 0u);  // consistent and outward: untouched
  // Half the faces reversed: exactly those are flipped back (outward wins over the tie).
  const TriangleMesh half = flipped(cube, {1, 3, 5, 7, 9, 11});
  const FaceOrientation h = flips_of(half);
  EXPECT_EQ(h.flips, 6u);
  for (size_t t = 0; t < 12; ++t) EXPECT_EQ(h.flipped[t], t % 2) << t;
  // All reversed (inward): closed, so turned outward whole.
  EXPECT_EQ(flips_of(flipped(cube, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11})).flips, 12u);
  // Open (no top) with one face reversed: the majority decides.
  TriangleMesh open = cube;
  open.triangles.erase(open.triangles.begin() + 2, open.triangles.begin() + 4);
  const FaceOrientation o = flips_of(flipped(open, {6}));
  EXPECT_EQ(o.flips, 1u);
  EXPECT_EQ(o.flipped[6], 1);
  // Two cubes, one inward: each component on its own.
  TriangleMesh two = cube;
  test::append(two, flipped(test::make_box({2, 0, 0}, {3, 1, 1}), {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
  const FaceOrientation t2 = flips_of(two);
  EXPECT_EQ(t2.flips, 12u);
  for (size_t t = 12; t < 24; ++t) EXPECT_EQ(t2.flipped[t], 1) << t;
  EXPECT_EQ(t2.non_orientable, 0u);
  // A hollow cube: the cavity's faces point into it (negative volume, inside the outer cube), and an inner
  // part pointing outward: both are left as they are; the cavity with one face reversed is mended to inward.
  TriangleMesh hollow = cube;
  const TriangleMesh cavity =
      flipped(test::make_box({0.25, 0.25, 0.25}, {0.75, 0.75, 0.75}), {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11});
  test::append(hollow, cavity);
  EXPECT_EQ(flips_of(hollow).flips, 0u);
  TriangleMesh assembly = cube;
  test::append(assembly, test::make_box({0.25, 0.25, 0.25}, {0.75, 0.75, 0.75}));
  EXPECT_EQ(flips_of(assembly).flips, 0u);
  TriangleMesh dented = cube;
  test::append(dented, flipped(cavity, {4}));
  const FaceOrientation dn = flips_of(dented);
  EXPECT_EQ(dn.flips, 1u);
  EXPECT_EQ(dn.flipped[12 + 4], 1);
}

}  // namespace
}  // namespace voxshell

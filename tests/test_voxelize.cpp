// The voxmap pipeline against analytic answers: a box and a sphere at several resolutions, every method,
// bands, encodings, the union of overlapping parts, and the memory guard.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>

#include "core/point_triangle_distance.h"
#include "formats/voxmap_file.h"
#include "test_util.h"
#include "voxelizer/voxelize.h"

namespace voxshell {
namespace {

using test::box_signed_distance;

Vec3 center(const VoxmapData& m, size_t v) {
  const uint32_t i = uint32_t(v % m.dims[0]), j = uint32_t((v / m.dims[0]) % m.dims[1]),
                 k = uint32_t(v / (size_t(m.dims[0]) * m.dims[1]));
  return m.origin + Vec3{i + 0.5, j + 0.5, k + 0.5} * m.voxel_size;
}

// Stored float32 vs a double reference: 1e-6 voxel plus the float rounding of the stored value.
double tolerance(const VoxmapData& m, double ref) {
  return 1e-6 * m.voxel_size + std::fabs(ref) * 1.2e-7;
}

VoxmapData run(const TriangleMesh& mesh, VoxelizeOptions opt, VoxelizeReport* rep = nullptr) {
  auto r = voxelize(mesh, opt, rep);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return r.ok() ? std::move(r).value() : VoxmapData{};
}

const Vec3 kLo{0.13, -0.5, 2.0}, kHi{1.07, 0.31, 2.9};

TEST(VoxelizeBox, ExactMatchesClosedFormAtSeveralResolutions) {
  const TriangleMesh box = test::make_box(kLo, kHi);
  for (int res : {8, 16, 33, 64}) {
    VoxelizeOptions opt;
    opt.resolution = res;
    opt.band_out = 2.5;
    const VoxmapData m = run(box, opt);
    ASSERT_EQ(m.count(), m.values.size());
    size_t inside = 0;
    for (size_t v = 0; v < m.count(); ++v) {
      const double ref = box_signed_distance(center(m, v), kLo, kHi);
      const double clamped = std::max(ref, -opt.band_out * m.voxel_size);
      ASSERT_NEAR(m.values[v], clamped, tolerance(m, clamped)) << "res " << res << " voxel " << v;
      // Inside/outside exactly right: interior voxels are inside, exterior voxels outside.
      if (m.classes[v] == VS_VOXEL_INTERIOR) {
        ASSERT_GT(ref, 0);
      }
      if (m.classes[v] == VS_VOXEL_EXTERIOR) {
        ASSERT_LT(ref, 0);
      }
      inside += ref > 0;
    }
    EXPECT_GT(inside, 0u);
  }
}

TEST(VoxelizeSphere, ExactEqualsBruteForceAndTheSphereWithinItsFacets) {
  const Vec3 c{0.3, -0.1, 0.2};
  const double R = 1.0;
  const TriangleMesh sphere = test::make_icosphere(c, R, 3);
  // How far the facets lie inside the true sphere (computed, not assumed).
  double sagitta = 0;
  for (const auto& t : sphere.triangles) {
    const Vec3 a = sphere.vertices[t[0]], b = sphere.vertices[t[1]], d = sphere.vertices[t[2]];
    const Vec3 n = cross(b - a, d - a);
    sagitta = std::max(sagitta, R - dot(a - c, n) / norm(n));
  }
  for (int res : {12, 24, 40}) {
    VoxelizeOptions opt;
    opt.resolution = res;
    opt.band_out = 2;
    const VoxmapData m = run(sphere, opt);
    const double h = m.voxel_size;
    for (size_t v = 0; v < m.count(); ++v) {
      const Vec3 p = center(m, v);
      const Vec3 pl = (p - m.origin) / h;
      double best = HUGE_VAL;
      bool inside = true;  // convex: inside iff behind every face plane
      for (const auto& t : sphere.triangles) {
        const Vec3 a = (sphere.vertices[t[0]] - m.origin) / h, b = (sphere.vertices[t[1]] - m.origin) / h,
                   d = (sphere.vertices[t[2]] - m.origin) / h;
        best = std::min(best, closest_on_triangle(pl, a, b, d, false).dist2);
        if (dot(pl - a, cross(b - a, d - a)) >= 0) inside = false;
      }
      const double dist = std::sqrt(best) * h;
      if (!inside && dist > opt.band_out * h) {
        ASSERT_FLOAT_EQ(m.values[v], float(-opt.band_out * h));
        continue;
      }
      const double ref = inside ? dist : -dist;
      ASSERT_NEAR(m.values[v], ref, tolerance(m, ref)) << "res " << res;
      ASSERT_EQ(m.values[v] > 0, inside);
      // And against the analytic sphere, within the facets' sagitta.
      ASSERT_NEAR(m.values[v], R - norm(p - c), sagitta + tolerance(m, ref));
    }
  }
}

// Range of (chamfer length / Euclidean length) over integer displacements, derived from the mask's weights.
std::pair<double, double> chamfer_ratio_range(bool five) {
  double lo = HUGE_VAL, hi = 0;
  for (int a = 0; a <= 24; ++a)
    for (int b = 0; b <= a; ++b)
      for (int c = 0; c <= b; ++c) {
        if (a == 0) continue;
        double len;
        if (!five) {
          len = (a - b) + (b - c) * 4.0 / 3.0 + c * 5.0 / 3.0;
        } else {
          // Shortest path over the 5x5x5 steps, by dynamic programming on the sorted displacement.
          static double dp[25][25][25];
          static bool init = false;
          if (!init) {
            const int steps[6][3] = {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {2, 1, 0}, {2, 1, 1}, {2, 2, 1}};
            for (int x = 0; x <= 24; ++x)
              for (int y = 0; y <= 24; ++y)
                for (int z = 0; z <= 24; ++z) dp[x][y][z] = (x || y || z) ? HUGE_VAL : 0;
            for (int s = 0; s <= 72; ++s)
              for (int x = 0; x <= 24; ++x)
                for (int y = 0; y <= 24; ++y) {
                  const int z = s - x - y;
                  if (z < 0 || z > 24 || (!x && !y && !z)) continue;
                  for (auto& st : steps) {
                    int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
                    for (auto& pr : perm) {
                      const int px = x - st[pr[0]], py = y - st[pr[1]], pz = z - st[pr[2]];
                      if (px < 0 || py < 0 || pz < 0) continue;
                      const double w = std::sqrt(double(st[0] * st[0] + st[1] * st[1] + st[2] * st[2]));
                      dp[x][y][z] = std::min(dp[x][y][z], dp[px][py][pz] + w);
                    }
                  }
                }
            init = true;
          }
          len = dp[a][b][c];
        }
        const double r = len / std::sqrt(double(a * a + b * b + c * c));
        lo = std::min(lo, r);
        hi = std::max(hi, r);
      }
  return {lo, hi};
}

TEST(VoxelizeSphere, ChamferAndEdtStayInsideTheirErrorEnvelopes) {
  const TriangleMesh sphere = test::make_icosphere({0, 0, 0}, 1.0, 4);
  VoxelizeOptions opt;
  opt.resolution = 48;
  opt.band_out = 3;
  const VoxmapData exact = run(sphere, opt);
  const double h = exact.voxel_size, seed = std::sqrt(3.0) / 2;  // a surface voxel's distance is at most this
  std::map<vs_method, double> mean_error;
  for (vs_method method : {VS_METHOD_CHAMFER, VS_METHOD_CHAMFER5, VS_METHOD_EDT}) {
    opt.method = method;
    const VoxmapData m = run(sphere, opt);
    ASSERT_EQ(m.count(), exact.count());
    double max_err = 0, sum_err = 0;
    size_t exact_count = 0, interior = 0;
    const auto [rlo, rhi] = chamfer_ratio_range(method == VS_METHOD_CHAMFER5);
    for (size_t v = 0; v < m.count(); ++v) {
      ASSERT_EQ(m.classes[v], exact.classes[v]);
      if (exact.classes[v] != VS_VOXEL_INTERIOR) continue;
      ++interior;
      const double de = exact.values[v] / h, dm = m.values[v] / h;
      max_err = std::max(max_err, std::fabs(dm - de));
      sum_err += std::fabs(dm - de);
      exact_count += std::fabs(dm - de) < 1e-5;
      if (method == VS_METHOD_EDT) {
        // A real surface point's distance: never below exact, at most sqrt(3) voxels above.
        ASSERT_GE(dm, de - 1e-5);
        ASSERT_LE(dm, de + std::sqrt(3.0) + 1e-5);
      } else {
        ASSERT_GE(dm, rlo * de - 1e-5) << method_name(method);
        ASSERT_LE(dm, rhi * (de + seed) + seed + 1e-5) << method_name(method);
      }
    }
    mean_error[method] = sum_err / double(interior);
    std::printf("%s: max error %.4f voxel, mean %.4f, exact at %zu of %zu interior voxels\n",
                method_name(method), max_err, mean_error[method], exact_count, interior);
    EXPECT_GT(max_err, 0.0) << method_name(method) << " cannot be exact everywhere on a sphere";
  }
  // The speed/accuracy ladder: chamfer is the coarsest, the 5x5x5 mask better, the EDT better still.
  EXPECT_LT(mean_error[VS_METHOD_EDT], mean_error[VS_METHOD_CHAMFER5]);
  EXPECT_LT(mean_error[VS_METHOD_CHAMFER5], mean_error[VS_METHOD_CHAMFER]);
}

// The chamfer passes run as a pipeline over slices, the EDT's lines in any order; any thread count must give
// the serial result bit for bit.
TEST(VoxelizeSphere, ChamferPipelineAndEdtMatchOneThread) {
  const TriangleMesh sphere = test::make_icosphere({0, 0, 0}, 1.0, 3);
  for (vs_method method : {VS_METHOD_CHAMFER, VS_METHOD_CHAMFER5, VS_METHOD_EDT}) {
    VoxelizeOptions opt;
    opt.resolution = 40;
    opt.method = method;
    VoxmapData one, many;
    tbb::task_arena(1).execute([&] { one = run(sphere, opt); });
    tbb::task_arena(4).execute([&] { many = run(sphere, opt); });
    EXPECT_EQ(one.values, many.values) << method_name(method);
  }
}

TEST(VoxelizeBands, ClampAndRecord) {
  const TriangleMesh box = test::make_box(kLo, kHi);
  VoxelizeOptions opt;
  opt.resolution = 40;
  opt.band_in = 2;
  opt.band_out = 1.5;
  for (vs_method method : {VS_METHOD_EXACT, VS_METHOD_CHAMFER, VS_METHOD_EDT}) {
    opt.method = method;
    const VoxmapData m = run(box, opt);
    EXPECT_EQ(m.band_in, 2);
    EXPECT_EQ(m.band_out, 1.5);
    const double h = m.voxel_size;
    for (size_t v = 0; v < m.count(); ++v) {
      const double ref = box_signed_distance(center(m, v), kLo, kHi);
      ASSERT_LE(m.values[v], 2 * h * (1 + 1e-6));
      ASSERT_GE(m.values[v], -1.5 * h * (1 + 1e-6));
      if (method == VS_METHOD_EXACT) {
        const double clamped = std::clamp(ref, -1.5 * h, 2 * h);
        ASSERT_NEAR(m.values[v], clamped, tolerance(m, clamped));
      }
    }
  }
}

TEST(VoxelizeEncoding, Int16QuantizationErrorIsHalfAStep) {
  const TriangleMesh sphere = test::make_icosphere({0, 0, 0}, 1.0, 3);
  VoxelizeOptions opt;
  opt.resolution = 32;
  const VoxmapData m = run(sphere, opt);
  const std::string b = encode_voxmap(m, VS_ENCODING_I16);
  vs_voxmap v;
  ASSERT_EQ(vs_voxmap_open(b.data(), b.size(), VS_VERIFY_PAYLOAD, &v), VS_OK);
  double max_err = 0;
  size_t idx = 0;
  for (uint32_t k = 0; k < m.dims[2]; ++k)
    for (uint32_t j = 0; j < m.dims[1]; ++j)
      for (uint32_t i = 0; i < m.dims[0]; ++i, ++idx)
        max_err = std::max(max_err, std::fabs(double(vs_voxmap_value(&v, i, j, k)) - m.values[idx]));
  EXPECT_LE(max_err, v.value_scale * 0.5 + 1e-7);
  EXPECT_GT(max_err, 0.0);
}

TEST(VoxelizeUnion, TwoOverlappingBoxesMeasureDepthToTheUnion) {
  // A and B overlap in [1,2] x [0,1] x [0,1]; their union is the box [0,3] x [0,1] x [0,1], so the faces x=2
  // of A and x=1 of B are buried and must not shorten the depth.
  TriangleMesh mesh = test::make_box({0, 0, 0}, {2, 1, 1});
  test::append(mesh, test::make_box({1, 0, 0}, {3, 1, 1}));
  for (vs_method method : {VS_METHOD_EXACT, VS_METHOD_EDT}) {
    VoxelizeOptions opt;
    opt.resolution = 30;
    opt.band_out = 2;
    opt.method = method;
    VoxelizeReport rep;
    const VoxmapData m = run(mesh, opt, &rep);
    EXPECT_TRUE(rep.union_used);
    EXPECT_GT(rep.buried_surface_voxels, 0u);
    size_t deep = 0;
    for (size_t v = 0; v < m.count(); ++v) {
      const double ref = std::max(box_signed_distance(center(m, v), {0, 0, 0}, {3, 1, 1}), -2 * m.voxel_size);
      if (method == VS_METHOD_EXACT) {
        ASSERT_NEAR(m.values[v], ref, tolerance(m, ref)) << v;
      } else {  // magnitude: never below exact, at most sqrt(3) voxels above; same sign
        ASSERT_EQ(m.values[v] > 0, ref > 0);
        ASSERT_GE(std::fabs(m.values[v]), std::fabs(ref) - 1e-5 * m.voxel_size);
        ASSERT_LE(std::fabs(m.values[v]), std::fabs(ref) + std::sqrt(3.0) * m.voxel_size);
      }
      deep += ref > 0.4;
    }
    EXPECT_GT(deep, 0u);
  }
  // Without the union, the buried face at x=2 caps the depth near it: the test above would fail.
  VoxelizeOptions off;
  off.resolution = 30;
  off.union_mode = UnionMode::kOff;
  const VoxmapData m = run(mesh, off);
  double worst = 0;
  for (size_t v = 0; v < m.count(); ++v)
    worst = std::max(worst, box_signed_distance(center(m, v), {0, 0, 0}, {3, 1, 1}) - double(m.values[v]));
  EXPECT_GT(worst, 0.3);
}

// Parts that do not cross (a box buried in another, and a slab apart): every face is wholly kept or buried,
// so surface voxels are signed by pseudonormals instead of the parts' winding numbers; values are the closed
// form to the union (exact everywhere, chamfer at its seeds).
TEST(VoxelizeUnion, PartsThatDoNotCrossAreSignedByPseudonormals) {
  TriangleMesh mesh = test::make_box({0, 0, 0}, {2, 2, 2});
  test::append(mesh, test::make_box({0.5, 0.6, 0.7}, {1.5, 1.3, 1.2}));   // buried whole
  test::append(mesh, test::make_box({2.5, -0.5, 0.5}, {3.0, 2.5, 1.5}));  // apart
  auto ref = [](Vec3 p) {
    return std::max(box_signed_distance(p, {0, 0, 0}, {2, 2, 2}),
                    box_signed_distance(p, {2.5, -0.5, 0.5}, {3.0, 2.5, 1.5}));
  };
  for (vs_method method : {VS_METHOD_EXACT, VS_METHOD_CHAMFER}) {
    VoxelizeOptions opt;
    opt.resolution = 40;
    opt.band_out = 1;
    opt.method = method;
    VoxelizeReport rep;
    const VoxmapData m = run(mesh, opt, &rep);
    ASSERT_TRUE(rep.union_used);
    EXPECT_EQ(rep.contested_triangles, 0u);
    EXPECT_TRUE(rep.union_pseudonormal_signs);
    size_t checked = 0;
    for (size_t v = 0; v < m.count(); ++v) {
      const double r = std::max(ref(center(m, v)), -1 * m.voxel_size);
      if (method == VS_METHOD_EXACT) {
        ASSERT_NEAR(m.values[v], r, tolerance(m, r)) << v;
      } else if (m.classes[v] == VS_VOXEL_SURFACE) {  // seeds: exact, and on the right side
        ASSERT_NEAR(m.values[v], r, tolerance(m, r)) << v;
      }
      ++checked;
    }
    EXPECT_GT(checked, 1000u);
  }
}

TEST(VoxelizeUnion, ProtrudingPartIsExactToTheUnion) {
  // B pokes out of A's face x=4; depth is measured to the union's boundary.
  TriangleMesh mesh = test::make_box({0, 0, 0}, {4, 2, 2});
  test::append(mesh, test::make_box({3, 0.5, 0.5}, {5, 1.5, 1.5}));
  // Closed-form distance to the union boundary: A's faces (x=4 with B's cross-section cut out) and B's faces
  // outside A.
  struct Rect {
    int axis;
    double at, u0, u1, v0, v1;
    bool hole;
    double h0, h1, g0, g1;
  };
  const std::vector<Rect> rects = {
      {0, 0, 0, 2, 0, 2, false, 0, 0, 0, 0},         {0, 4, 0, 2, 0, 2, true, 0.5, 1.5, 0.5, 1.5},
      {1, 0, 0, 4, 0, 2, false, 0, 0, 0, 0},         {1, 2, 0, 4, 0, 2, false, 0, 0, 0, 0},
      {2, 0, 0, 4, 0, 2, false, 0, 0, 0, 0},         {2, 2, 0, 4, 0, 2, false, 0, 0, 0, 0},
      {0, 5, 0.5, 1.5, 0.5, 1.5, false, 0, 0, 0, 0}, {1, 0.5, 4, 5, 0.5, 1.5, false, 0, 0, 0, 0},
      {1, 1.5, 4, 5, 0.5, 1.5, false, 0, 0, 0, 0},   {2, 0.5, 4, 5, 0.5, 1.5, false, 0, 0, 0, 0},
      {2, 1.5, 4, 5, 0.5, 1.5, false, 0, 0, 0, 0}};
  auto dist = [&](Vec3 p) {
    double best = HUGE_VAL;
    for (const Rect& r : rects) {
      const int ua = r.axis == 0 ? 1 : 0, va = r.axis == 2 ? 1 : 2;
      const double pn = p[r.axis] - r.at, pu = p[ua], pv = p[va];
      double du, dv;
      if (r.hole && pu > r.h0 && pu < r.h1 && pv > r.g0 && pv < r.g1) {
        du = std::min(pu - r.h0, r.h1 - pu);
        dv = std::min(pv - r.g0, r.g1 - pv);
        const double inplane = std::min(du, dv);
        best = std::min(best, std::sqrt(pn * pn + inplane * inplane));
        continue;
      }
      du = std::max({r.u0 - pu, 0.0, pu - r.u1});
      dv = std::max({r.v0 - pv, 0.0, pv - r.v1});
      best = std::min(best, std::sqrt(pn * pn + du * du + dv * dv));
    }
    return best;
  };
  auto inside = [](Vec3 p) {
    return (p.x > 0 && p.x < 4 && p.y > 0 && p.y < 2 && p.z > 0 && p.z < 2) ||
           (p.x > 3 && p.x < 5 && p.y > 0.5 && p.y < 1.5 && p.z > 0.5 && p.z < 1.5);
  };
  VoxelizeOptions opt;
  opt.resolution = 40;
  opt.band_out = 1;
  const VoxmapData m = run(mesh, opt);
  size_t exact = 0, interior = 0;
  for (size_t v = 0; v < m.count(); ++v) {
    const Vec3 p = center(m, v);
    if (!inside(p)) continue;
    ++interior;
    const double ref = dist(p);
    ASSERT_GT(m.values[v], 0);
    ASSERT_NEAR(m.values[v], ref, tolerance(m, ref)) << p.x << " " << p.y << " " << p.z;
    ++exact;
  }
  EXPECT_EQ(exact, interior);
  EXPECT_GT(interior, 1000u);
}

TEST(VoxelizeUnion, ObliquePartsAreExactToTheUnion) {
  // B, a cube turned about a skew axis, pokes through A's face x = 2: the two surfaces cross at angles inside
  // voxels, where clipping to the voxel alone would keep or drop a fragment whole.
  TriangleMesh mesh = test::make_box({0, 0, 0}, {2, 2, 2});
  TriangleMesh b = test::make_box({-0.6, -0.6, -0.6}, {0.6, 0.6, 0.6});
  const Vec3 axis = Vec3{1, 2, 0.5} / norm(Vec3{1, 2, 0.5});
  const double c = std::cos(0.5), s = std::sin(0.5);
  auto rotate = [&](Vec3 v, double sn) {  // Rodrigues; sn = -s turns back
    return v * c + cross(axis, v) * sn + axis * (dot(axis, v) * (1 - c));
  };
  const Vec3 at{2, 1.1, 0.9};
  for (Vec3& v : b.vertices) v = rotate(v, s) + at;
  test::append(mesh, b);
  auto in_a = [](Vec3 p) { return p.x > 0 && p.x < 2 && p.y > 0 && p.y < 2 && p.z > 0 && p.z < 2; };
  auto in_b = [&](Vec3 p) {
    const Vec3 q = rotate(p - at, -s);
    return std::fabs(q.x) < 0.6 && std::fabs(q.y) < 0.6 && std::fabs(q.z) < 0.6;
  };
  VoxelizeOptions opt;
  opt.resolution = 36;
  opt.band_out = 1;
  VoxelizeReport rep;
  const VoxmapData m = run(mesh, opt, &rep);
  ASSERT_TRUE(rep.union_used);
  // Reference: the nearest triangle point q is on the union's boundary when the point just beyond it, along
  // the ray from p, is outside both cubes (closed-form tests); then the depth is |p - q| exactly. Otherwise q
  // is buried and the depth is larger than |p - q|.
  size_t resolved = 0, interior = 0;
  for (size_t v = 0; v < m.count(); ++v) {
    const Vec3 p = center(m, v);
    if (!in_a(p) && !in_b(p)) continue;
    ++interior;
    ClosestPoint best{{0, 0, 0}, HUGE_VAL, TriFeature::kFace};
    for (const auto& t : mesh.triangles) {
      const ClosestPoint cp =
          closest_on_triangle(p, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], false);
      if (cp.dist2 < best.dist2) best = cp;
    }
    const double d = std::sqrt(best.dist2);
    const Vec3 beyond = best.point + (best.point - p) * (1e-6 / d);
    ASSERT_GT(m.values[v], 0) << p.x << " " << p.y << " " << p.z;
    if (in_a(beyond) || in_b(beyond)) {
      ASSERT_GE(m.values[v], d - tolerance(m, d));
      continue;
    }
    ++resolved;
    ASSERT_NEAR(m.values[v], d, tolerance(m, d)) << p.x << " " << p.y << " " << p.z;
  }
  EXPECT_GT(interior, 3000u);
  EXPECT_GT(double(resolved), 0.6 * double(interior));
}

TEST(VoxelizeGuards, RefusesAGridThatCannotFitAndCancels) {
  const TriangleMesh box = test::make_box(kLo, kHi);
  VoxelizeOptions opt;
  opt.resolution = 2000;
  opt.max_memory = 64ull << 20;
  auto r = voxelize(box, opt);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Code::kTooLarge);
  EXPECT_EQ(r.status().field(), "resolution");

  VoxelizeOptions c;
  c.resolution = 32;
  c.progress = [](const std::string&, double f) { return f < 0.5; };
  auto cancelled = voxelize(box, c);
  ASSERT_FALSE(cancelled.ok());
  EXPECT_EQ(cancelled.status().code(), Code::kCancelled);

  VoxelizeOptions bad;
  bad.resolution = 0;
  EXPECT_EQ(voxelize(box, bad).status().field(), "voxel_size");
  bad.resolution = 10;
  bad.band_out = -1;
  EXPECT_EQ(voxelize(box, bad).status().code(), Code::kInvalidInput);
  EXPECT_EQ(voxelize(box, bad).status().field(), "band_out");
  bad.band_out = 3;
  bad.band_in = NAN;
  EXPECT_EQ(voxelize(box, bad).status().field(), "band_in");
  bad.band_in = -1;
  bad.resolution = 0;
  bad.voxel_size = 1e-7;  // 2^20 voxels along an axis at most
  EXPECT_EQ(voxelize(box, bad).status().code(), Code::kTooLarge);
  EXPECT_EQ(voxelize(box, bad).status().field(), "voxel_size");
  // What a voxmap file cannot hold, and bands past its limit (2147483647 once overflowed the margin).
  for (double h : {1e-300, 1e300, 1e-10}) {
    bad.voxel_size = h;
    EXPECT_EQ(voxelize(box, bad).status().code(), Code::kInvalidInput) << h;
    EXPECT_EQ(voxelize(box, bad).status().field(), "voxel_size") << h;
  }
  bad.voxel_size = 0.1;
  for (double band : {2147483647.0, 1e12, 1048577.0}) {
    bad.band_out = band;
    EXPECT_EQ(voxelize(box, bad).status().field(), "band_out") << band;
    bad.band_out = 3;
    bad.band_in = band;
    EXPECT_EQ(voxelize(box, bad).status().field(), "band_in") << band;
    bad.band_in = -1;
  }
}

}  // namespace
}  // namespace voxshell

// Point shells: analytic shapes with known answers (sphere, cube, boxes), the coverage guarantee measured
// independently on shared meshes, the hierarchy's invariants, and the .vps / PLY / Draco round trips.
#include <draco/compression/decode.h>
#include <gtest/gtest.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <cmath>
#include <cstring>
#include <random>

#include "formats/atomic_file.h"
#include "formats/pointshell_file.h"
#include "pointshell/mass_properties.h"
#include "pointshell/point_grid.h"
#include "pointshell/point_shell.h"
#include "test_util.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxshell/vps_layout.h"

namespace voxshell {
namespace {

PointShellData build(const TriangleMesh& m, vs_sampling method, double spacing, double density = 1) {
  PointShellOptions o;
  o.method = method;
  o.spacing = spacing;
  o.density = density;
  auto s = build_point_shell(m, o);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? s.value() : PointShellData{};
}

double mesh_area(const TriangleMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles)
    a += 0.5 * norm(cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
  return a;
}

Vec3 at(const std::array<float, 3>& v) {
  return {v[0], v[1], v[2]};
}

// Random points uniform by area on the mesh (a different generator from the sampler's).
std::vector<Vec3> area_samples(const TriangleMesh& m, size_t n, unsigned seed) {
  std::vector<double> cdf;
  double a = 0;
  for (const auto& t : m.triangles) {
    a += 0.5 * norm(cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
    cdf.push_back(a);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> out;
  for (size_t i = 0; i < n; ++i) {
    const size_t t =
        std::min(cdf.size() - 1, size_t(std::lower_bound(cdf.begin(), cdf.end(), u(rng) * a) - cdf.begin()));
    double r1 = u(rng), r2 = u(rng);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const auto& f = m.triangles[t];
    out.push_back(m.vertices[f[0]] + (m.vertices[f[1]] - m.vertices[f[0]]) * r1 +
                  (m.vertices[f[2]] - m.vertices[f[0]]) * r2);
  }
  return out;
}

TEST(PointShell, SphereNormalsPointToTheCenterAndPointsLieOnTheSurface) {
  const Vec3 c{0.3, -0.2, 0.1};
  const double r = 2.0;
  const TriangleMesh m = test::make_icosphere(c, r, 4);
  // The faces' angular radius bounds how far a face normal can turn from the direction to the center.
  const double edge = norm(m.vertices[m.triangles[0][1]] - m.vertices[m.triangles[0][0]]);
  const double max_angle = edge / r;  // generous: about twice the face's angular radius
  for (vs_sampling method : {VS_SAMPLING_VOXEL, VS_SAMPLING_POISSON}) {
    const PointShellData s = build(m, method, 0.1);
    ASSERT_GT(s.points.size(), 1000u);
    const double inscribed = r * std::cos(max_angle);  // faces lie between this radius and r
    for (size_t i = 0; i < s.points.size(); ++i) {
      const Vec3 p = at(s.points[i]), n = at(s.normals[i]);
      const double rad = norm(p - c);
      ASSERT_LE(rad, r * (1 + 1e-6)) << sampling_name(method);
      ASSERT_GE(rad, inscribed) << sampling_name(method);
      ASSERT_NEAR(norm(n), 1.0, 1e-6);
      ASSERT_GT(dot(n, (c - p) / rad), std::cos(max_angle)) << sampling_name(method) << " point " << i;
    }
    EXPECT_LT(s.surface_error, 1e-5);
    EXPECT_LE(s.coverage, s.spacing);
  }
}

TEST(PointShell, CubeNormalsAreExactFaceNormalsAndPointInwards) {
  const Vec3 lo{-1, -0.5, 0.25}, hi{1.5, 1, 1.75};
  const TriangleMesh m = test::make_box(lo, hi);
  for (vs_sampling method : {VS_SAMPLING_VOXEL, VS_SAMPLING_POISSON}) {
    const PointShellData s = build(m, method, 0.1);
    ASSERT_GT(s.points.size(), 500u);
    int on_edges = 0;
    for (size_t i = 0; i < s.points.size(); ++i) {
      const Vec3 p = at(s.points[i]), n = at(s.normals[i]);
      // Exactly one of the six axis directions.
      int nonzero = 0;
      for (int a = 0; a < 3; ++a) {
        ASSERT_TRUE(n[a] == 0 || n[a] == 1 || n[a] == -1) << n[a];
        nonzero += n[a] != 0;
      }
      ASSERT_EQ(nonzero, 1);
      // Inwards, even on edges and corners: a step along the normal enters the box.
      const Vec3 q = p + n * 1e-3;
      for (int a = 0; a < 3; ++a) ASSERT_TRUE(q[a] > lo[a] - 1e-9 && q[a] < hi[a] + 1e-9);
      for (int a = 0; a < 3; ++a) {
        if (n[a] != 0) continue;
        const bool at_bound = std::fabs(p[a] - lo[a]) < 1e-6 || std::fabs(p[a] - hi[a]) < 1e-6;
        on_edges += at_bound;
      }
      // The point is on the face its normal belongs to.
      for (int a = 0; a < 3; ++a)
        if (n[a] != 0) {
          ASSERT_NEAR(p[a], n[a] > 0 ? lo[a] : hi[a], 1e-6);
        }
    }
    if (method == VS_SAMPLING_VOXEL) {
      EXPECT_GT(on_edges, 0);  // closest points of voxels beyond an edge land on it
    }
  }
}

TEST(PointShell, CoverageHoldsOnSharedMeshesAndCountFollowsTheArea) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  for (const char* name : {"armadillo.off", "fandisk.off", "lever.stl", "elephant-with-holes.off"}) {
    auto mesh = load_mesh(test::mesh_path(name));
    ASSERT_TRUE(mesh.ok());
    const TriangleMesh& m = mesh.value();
    const double diag = norm(m.bbox_max() - m.bbox_min());
    const double area = mesh_area(m), spacing = diag / 60;
    for (vs_sampling method : {VS_SAMPLING_VOXEL, VS_SAMPLING_POISSON}) {
      const PointShellData s = build(m, method, spacing);
      ASSERT_FALSE(s.points.empty());
      EXPECT_LE(s.coverage, spacing * (1 + 1e-12)) << name;
      // Independent check: random surface points each have a shell point within the spacing.
      std::vector<Vec3> pts;
      for (const auto& p : s.points) pts.push_back(at(p));
      const PointGrid grid(pts, spacing);
      double worst = 0;
      for (const Vec3& q : area_samples(m, 20000, 99))
        worst = std::max(worst, std::sqrt(grid.nearest2_within(q, 2 * spacing)));
      EXPECT_LE(worst, spacing) << name << " " << sampling_name(method);
      EXPECT_LE(worst, s.coverage + 1e-6 * spacing) << name;
      // Count near area / S^2 (Poisson: 2 / sqrt(3) A / S^2; voxels: A / S^2 times 1 .. sqrt(3)).
      const double ratio = double(s.points.size()) / (area / (spacing * spacing));
      EXPECT_GT(ratio, 0.7) << name << " " << sampling_name(method);
      EXPECT_LT(ratio, 2.0) << name << " " << sampling_name(method);
      // On the surface, to float precision of the coordinates.
      EXPECT_LT(s.surface_error, 1e-6 * diag) << name;
    }
  }
}

TEST(PointShell, PoissonPointsAreSpreadOut) {
  const TriangleMesh m = test::make_icosphere({0, 0, 0}, 1.0, 4);
  const PointShellData s = build(m, VS_SAMPLING_POISSON, 0.08);
  std::vector<Vec3> pts;
  for (const auto& p : s.points) pts.push_back(at(p));
  const PointGrid grid(pts, 0.08);
  // Blue noise: the nearest neighbour is rarely much closer than the spacing (uniform random points would
  // have about a third of their nearest neighbours within a third of it).
  size_t close = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    double best = HUGE_VAL;
    grid.for_each_within(pts[i], 0.08, [&](uint32_t j, double d2) {
      if (j != i) best = std::min(best, d2);
    });
    close += best < (0.08 * 0.35) * (0.08 * 0.35);
  }
  EXPECT_LT(double(close) / double(pts.size()), 0.02);
}

void expect_matrix_near(const double a[3][3], const double b[3][3], double tol) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(a[i][j], b[i][j], tol) << i << "," << j;
}

TEST(MassProperties, BoxAndOffCenterBoxMatchTheClosedForm) {
  const double a = 2, b = 3, c = 5, rho = 7.5;
  for (const Vec3 lo : {Vec3{-1, -1.5, -2.5}, Vec3{10, -20, 3}}) {
    const TriangleMesh m = test::make_box(lo, lo + Vec3{a, b, c});
    const MassProperties p = with_density(mesh_mass_properties(m.vertices, m.triangles), rho);
    const double mass = rho * a * b * c;
    EXPECT_NEAR(p.volume, a * b * c, 1e-12);
    EXPECT_NEAR(p.mass, mass, 1e-9);
    EXPECT_NEAR(norm(p.center_of_mass - (lo + Vec3{a, b, c} * 0.5)), 0, 1e-12);
    const double want[3][3] = {{mass * (b * b + c * c) / 12, 0, 0},
                               {0, mass * (a * a + c * c) / 12, 0},
                               {0, 0, mass * (a * a + b * b) / 12}};
    expect_matrix_near(p.inertia, want, 1e-9 * mass);
    EXPECT_NEAR(p.principal_moments[0], want[2][2], 1e-9 * mass);  // ascending: smallest about z (a, b short)
    EXPECT_NEAR(p.principal_moments[2], want[0][0], 1e-9 * mass);
  }
}

TEST(MassProperties, RotatedBoxHasPrincipalAxesAlongItsSides) {
  TriangleMesh m = test::make_box({-1, -2, -4}, {1, 2, 4});  // sides 2, 4, 8
  const double ang = 0.4;
  for (Vec3& v : m.vertices)
    v = {std::cos(ang) * v.x - std::sin(ang) * v.y, std::sin(ang) * v.x + std::cos(ang) * v.y, v.z};
  const MassProperties p = with_density(mesh_mass_properties(m.vertices, m.triangles), 1);
  const double mass = 64;
  EXPECT_NEAR(p.principal_moments[0], mass * (4 + 16) / 12, 1e-9);   // about the long side (z)
  EXPECT_NEAR(p.principal_moments[1], mass * (4 + 64) / 12, 1e-9);   // about the middle one
  EXPECT_NEAR(p.principal_moments[2], mass * (16 + 64) / 12, 1e-9);  // about the short one
  EXPECT_NEAR(std::fabs(p.principal_axes[0][2]), 1, 1e-9);
  EXPECT_NEAR(std::fabs(p.principal_axes[1][0] * -std::sin(ang) + p.principal_axes[1][1] * std::cos(ang)), 1,
              1e-9);
  // Right-handed, orthonormal.
  const Vec3 e0{p.principal_axes[0][0], p.principal_axes[0][1], p.principal_axes[0][2]};
  const Vec3 e1{p.principal_axes[1][0], p.principal_axes[1][1], p.principal_axes[1][2]};
  const Vec3 e2{p.principal_axes[2][0], p.principal_axes[2][1], p.principal_axes[2][2]};
  EXPECT_NEAR(dot(cross(e0, e1), e2), 1, 1e-12);
}

TEST(MassProperties, SphereAndInvertedOrientation) {
  const double r = 1.5;
  TriangleMesh m = test::make_icosphere({1, 2, 3}, r, 5);
  MassProperties p = with_density(mesh_mass_properties(m.vertices, m.triangles), 2);
  const double v = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(p.volume / v, 1, 3e-3);  // the polyhedron is inscribed
  EXPECT_NEAR(p.principal_moments[0] / (0.4 * p.mass * r * r), 1, 6e-3);
  EXPECT_NEAR(p.principal_moments[2] / p.principal_moments[0], 1, 1e-3);
  EXPECT_NEAR(norm(p.center_of_mass - Vec3{1, 2, 3}), 0, 1e-9);
  // Faces turned inwards: same properties.
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  const MassProperties q = with_density(mesh_mass_properties(m.vertices, m.triangles), 2);
  EXPECT_NEAR(q.volume, p.volume, 1e-12);
  expect_matrix_near(q.inertia, p.inertia, 1e-9);
}

TEST(MassProperties, OpenMeshFallsBackToItsVoxelization) {
  TriangleMesh m = test::make_box({0, 0, 0}, {2, 2, 2});
  m.triangles.pop_back();  // a hole in one face
  PointShellOptions o;
  o.spacing = 0.2;
  o.mass = 16;
  PointShellReport rep;
  auto s = build_point_shell(m, o, &rep);
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(rep.closed);
  EXPECT_FALSE(s->mass_from_closed_mesh);
  const Warning* w = find_warning(rep.warnings, WarningCode::kMassFromVoxelization);
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->count, 0u);  // not closed (1: closed but enclosing no volume)
  EXPECT_NEAR(s->volume, 8, 8 * 0.05);
  EXPECT_DOUBLE_EQ(s->mass, 16);
  EXPECT_NEAR(norm(s->center_of_mass - Vec3{1, 1, 1}), 0, 0.05);
  EXPECT_NEAR(s->inertia[0][0], 16 * 8.0 / 12, 16 * 8.0 / 12 * 0.08);
}

TEST(PointShell, HierarchySpheresContainTheirPointsAndTileTheRanges) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  auto mesh = load_mesh(test::mesh_path("fandisk.off"));
  ASSERT_TRUE(mesh.ok());
  const PointShellData s =
      build(mesh.value(), VS_SAMPLING_POISSON, norm(mesh->bbox_max() - mesh->bbox_min()) / 80);
  ASSERT_GT(s.nodes.size(), 10u);
  EXPECT_EQ(s.nodes[0].first, 0u);
  EXPECT_EQ(s.nodes[0].count, s.points.size());
  uint32_t next_child = 1;
  size_t leaf_points = 0;
  for (uint32_t i = 0; i < s.nodes.size(); ++i) {
    const vs_pointshell_node& n = s.nodes[i];
    for (uint32_t k = n.first; k < n.first + n.count; ++k) {
      const float dx = s.points[k][0] - n.center[0], dy = s.points[k][1] - n.center[1],
                  dz = s.points[k][2] - n.center[2];
      ASSERT_LE(std::sqrt(dx * dx + dy * dy + dz * dz), n.radius);  // in float, as a runtime would test
    }
    ASSERT_GE(n.representative, n.first);
    ASSERT_LT(n.representative, n.first + n.count);
    if (n.child_count == 0) {
      leaf_points += n.count;
      EXPECT_LE(n.count, 8u);
      continue;
    }
    ASSERT_EQ(n.first_child, next_child);  // breadth-first: coarse to fine
    next_child += n.child_count;
    uint32_t at_point = n.first;
    for (uint32_t c = 0; c < n.child_count; ++c) {
      ASSERT_EQ(s.nodes[n.first_child + c].first, at_point);
      at_point += s.nodes[n.first_child + c].count;
    }
    ASSERT_EQ(at_point, n.first + n.count);
  }
  EXPECT_EQ(next_child, s.nodes.size());
  EXPECT_EQ(leaf_points, s.points.size());
}

PointShellData small_shell() {
  return build(test::make_box({0, 0, 0}, {1, 2, 3}), VS_SAMPLING_POISSON, 0.25, 3.0);
}

TEST(PointShellFile, RoundTripKeepsEveryField) {
  const PointShellData s = small_shell();
  test::TempDir tmp;
  ASSERT_TRUE(write_pointshell(s, tmp.file("a.vps")).ok());
  auto r = read_pointshell(tmp.file("a.vps"));
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->points, s.points);
  EXPECT_EQ(r->normals, s.normals);
  ASSERT_EQ(r->nodes.size(), s.nodes.size());
  EXPECT_EQ(std::memcmp(r->nodes.data(), s.nodes.data(), s.nodes.size() * sizeof(s.nodes[0])), 0);
  EXPECT_EQ(r->mass, s.mass);
  EXPECT_EQ(r->density, 3.0);
  EXPECT_EQ(r->spacing, s.spacing);
  EXPECT_EQ(r->coverage, s.coverage);
  EXPECT_EQ(r->build_params, s.build_params);
  EXPECT_TRUE(r->mass_from_closed_mesh);
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(r->inertia[a][c], s.inertia[a][c]);
  EXPECT_TRUE(is_pointshell_file(tmp.file("a.vps")));
  EXPECT_EQ(encode_pointshell(r.value()), encode_pointshell(s));  // bytes are a function of the data
}

TEST(PointShellFile, HeaderHasTheSpecifiedLayout) {
  const PointShellData s = small_shell();
  const std::string b = encode_pointshell(s);
  auto u32 = [&](size_t o) {
    uint32_t v;
    std::memcpy(&v, b.data() + o, 4);
    return v;
  };
  auto u64 = [&](size_t o) {
    uint64_t v;
    std::memcpy(&v, b.data() + o, 8);
    return v;
  };
  auto f64 = [&](size_t o) {
    double v;
    std::memcpy(&v, b.data() + o, 8);
    return v;
  };
  EXPECT_EQ(b.substr(0, 8), "VOXSHVPS");
  EXPECT_EQ(u32(8), 1u);
  EXPECT_EQ(u32(12) % 64, 0u);
  EXPECT_EQ(u32(16), s.points.size());
  EXPECT_EQ(u32(20), s.nodes.size());
  EXPECT_EQ(u32(24), uint32_t(VS_SAMPLING_POISSON));
  EXPECT_EQ(u32(28), 1u);  // closed mesh
  EXPECT_EQ(f64(32), s.spacing);
  EXPECT_EQ(f64(104), s.mass);
  EXPECT_EQ(f64(120), 3.0);
  EXPECT_EQ(u64(328), u32(12));  // points right after the header
  EXPECT_EQ(u64(336) % 64, 0u);
  EXPECT_EQ(u64(344) % 64, 0u);
  EXPECT_EQ(b.size(), u64(344) + 48 * s.nodes.size());
  float x;
  std::memcpy(&x, b.data() + u64(328), 4);
  EXPECT_EQ(x, s.points[0][0]);
  EXPECT_EQ(u64(360), vs_xxh64(b.data() + u64(328), b.size() - u64(328), 0));
}

// A valid header hash over a modified header: the reader must still refuse the bad field.
std::string rehash(std::string b) {
  const uint32_t h = [&] {
    uint32_t v;
    std::memcpy(&v, b.data() + 12, 4);
    return v;
  }();
  const uint64_t hh = vs_vps_header_hash(reinterpret_cast<const unsigned char*>(b.data()), h);
  std::memcpy(&b[VS_VPS_OFF_HEADER_HASH], &hh, 8);
  return b;
}

vs_status open_bytes(const std::string& b, uint32_t flags = VS_VERIFY_PAYLOAD) {
  std::vector<uint32_t> aligned((b.size() + 3) / 4 + 1);
  std::memcpy(aligned.data(), b.data(), b.size());
  vs_pointshell s;
  return vs_pointshell_open(aligned.data(), b.size(), flags, &s);
}

TEST(PointShellFile, CorruptTruncatedAndHostileFilesAreRefused) {
  const std::string good = encode_pointshell(small_shell());
  ASSERT_EQ(open_bytes(good), VS_OK);
  for (size_t len = 0; len < good.size(); len += 1 + len / 7)
    EXPECT_NE(open_bytes(good.substr(0, len)), VS_OK) << len;
  std::mt19937 rng(3);
  for (int k = 0; k < 300; ++k) {
    std::string bad = good;
    bad[rng() % bad.size()] ^= char(1 + rng() % 255);
    EXPECT_NE(open_bytes(bad), VS_OK);
  }
  uint64_t nodes_off;
  std::memcpy(&nodes_off, good.data() + VS_VPS_OFF_NODES_OFFSET, 8);
  auto with_node_field = [&](uint32_t node, size_t field, uint32_t value) {
    std::string b = good;
    std::memcpy(&b[nodes_off + 48 * node + field], &value, 4);
    return b;  // the payload hash is now wrong: open without VS_VERIFY_PAYLOAD, as a runtime might
  };
  EXPECT_EQ(open_bytes(with_node_field(0, 24, 0), 0), VS_ERR_BAD_HEADER);   // root's children claimed again
  EXPECT_EQ(open_bytes(with_node_field(0, 28, 99), 0), VS_ERR_BAD_HEADER);  // too many children
  EXPECT_EQ(open_bytes(with_node_field(1, 16, 7), 0), VS_ERR_BAD_HEADER);   // child range off its slot
  EXPECT_EQ(open_bytes(with_node_field(0, 32, 1u << 30), 0), VS_ERR_BAD_HEADER);
  EXPECT_EQ(open_bytes(with_node_field(1, 0, 0x7FC00000u), 0), VS_ERR_BAD_HEADER);  // NaN center
  std::string count = good;
  const uint32_t huge = 0xFFFFFFFFu;
  std::memcpy(&count[VS_VPS_OFF_POINT_COUNT], &huge, 4);
  EXPECT_EQ(open_bytes(rehash(count)), VS_ERR_BAD_HEADER);
  std::string newer = good;
  const uint32_t v2 = 2;
  std::memcpy(&newer[VS_VPS_OFF_VERSION], &v2, 4);
  EXPECT_EQ(open_bytes(rehash(newer)), VS_ERR_UNSUPPORTED_VERSION);
  EXPECT_EQ(open_bytes(std::string("VOXSHVXM") + good.substr(8)), VS_ERR_BAD_MAGIC);
  test::TempDir tmp;
  ASSERT_TRUE(write_file_atomic(tmp.file("t.vps"), good.data(), 1000).ok());
  auto r = read_pointshell(tmp.file("t.vps"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find(tmp.file("t.vps")), std::string::npos);
}

TEST(PointShellFile, PlyAndDracoRoundTrips) {
  const PointShellData s = small_shell();
  test::TempDir tmp;
  ASSERT_TRUE(write_points_ply(s, tmp.file("a.ply")).ok());
  // PLY through OpenMesh, an independent reader.
  OpenMesh::TriMesh_ArrayKernelT<> pm;
  pm.request_vertex_normals();
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::VertexNormal;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(pm, tmp.file("a.ply"), opt));
  ASSERT_EQ(pm.n_vertices(), s.points.size());
  ASSERT_TRUE(opt.check(OpenMesh::IO::Options::VertexNormal));
  for (size_t i = 0; i < s.points.size(); ++i) {
    const auto vh = pm.vertex_handle(int(i));
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(pm.point(vh)[a], s.points[i][a]);
      EXPECT_EQ(pm.normal(vh)[a], s.normals[i][a]);
    }
  }
  ASSERT_TRUE(write_points_draco(s, tmp.file("a.drc")).ok());
  auto bytes = read_file_bytes(tmp.file("a.drc"));
  ASSERT_TRUE(bytes.ok());
  draco::DecoderBuffer db;
  db.Init(bytes->data(), bytes->size());
  draco::Decoder dec;
  auto pc = dec.DecodePointCloudFromBuffer(&db);
  ASSERT_TRUE(pc.ok());
  const auto& cloud = *pc.value();
  ASSERT_EQ(cloud.num_points(), s.points.size());
  const draco::PointAttribute* pos = cloud.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  const draco::PointAttribute* nrm = cloud.GetNamedAttribute(draco::GeometryAttribute::NORMAL);
  ASSERT_TRUE(pos && nrm);
  // 14-bit positions over a 3-unit box: within 3 / 2^14; 10-bit normals: within a few thousandths.
  for (draco::PointIndex i(0); i < cloud.num_points(); ++i) {
    float p[3], n[3];
    pos->GetMappedValue(i, p);
    nrm->GetMappedValue(i, n);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(p[a], s.points[i.value()][a], 3.0 / 16384);
      EXPECT_NEAR(n[a], s.normals[i.value()][a], 5e-3);
    }
  }
}

TEST(PointShell, BadOptionsAreRefusedWithAReason) {
  const TriangleMesh m = test::make_box({0, 0, 0}, {1, 1, 1});
  PointShellOptions o;
  EXPECT_FALSE(build_point_shell(m, o).ok());  // neither spacing nor points
  o.spacing = 0.1;
  o.points = 100;
  EXPECT_FALSE(build_point_shell(m, o).ok());  // both
  o.points = 0;
  o.density = 1;
  o.mass = 2;
  EXPECT_FALSE(build_point_shell(m, o).ok());  // both density and mass
  o.mass = 0;
  o.spacing = 1e-5;
  auto r = build_point_shell(m, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("points"), std::string::npos);
  o.spacing = 0.1;
  o.points = 0;
  EXPECT_TRUE(build_point_shell(m, o).ok());
  EXPECT_FALSE(build_point_shell(TriangleMesh{}, o).ok());
}

TEST(PointShell, PointsOptionGivesAboutThatMany) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  auto mesh = load_mesh(test::mesh_path("spot_triangulated.obj"));
  ASSERT_TRUE(mesh.ok());
  for (vs_sampling method : {VS_SAMPLING_VOXEL, VS_SAMPLING_POISSON}) {
    PointShellOptions o;
    o.method = method;
    o.points = 20000;
    auto s = build_point_shell(mesh.value(), o);
    ASSERT_TRUE(s.ok());
    EXPECT_GT(s->points.size(), 15000u) << sampling_name(method);
    EXPECT_LT(s->points.size(), 26000u) << sampling_name(method);
  }
}

}  // namespace
}  // namespace voxshell

// VPS contact forces (runtime/include/voxshell/contact.h) against closed forms: a box voxmap and single
// points, a cube shell pressed into a face, symmetry under the box's rotations, culling, saturation and bad
// input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "formats/pointshell_file.h"
#include "formats/voxmap_file.h"
#include "pointshell/point_shell.h"
#include "test_util.h"
#include "voxelizer/voxelize.h"
#include "voxshell/contact.h"
#include "voxshell/contact_pool.h"
#include "voxshell/vxm_layout.h"

namespace voxshell {
namespace {

// A voxmap and a point shell kept as bytes, with views into them, as a driver would hold them.
struct Scene {
  std::string map_bytes, shell_bytes;
  std::vector<unsigned char> blocks;  // the kernel's compact layout of the shell, when attached
  std::vector<unsigned char> bricks;  // and of the voxmap
  vs_voxmap map;
  vs_pointshell shell;
};

bool g_attach_blocks = false;  // open_scene() attaches the shell's compact blocks
bool g_attach_bricks = false;  // and the voxmap's bricks

std::string voxmap_bytes(const TriangleMesh& mesh, double h, vs_method method = VS_METHOD_EXACT,
                         double band_in = -1) {
  VoxelizeOptions o;
  o.voxel_size = h;
  o.method = method;
  o.band_out = 3;
  o.band_in = band_in;
  auto m = voxelize(mesh, o);
  EXPECT_TRUE(m.ok());
  return encode_voxmap(m.value(), VS_ENCODING_F32);
}

// A shell of the given points and normals (one leaf), center of mass `com`.
PointShellData hand_shell(const std::vector<std::array<float, 3>>& p,
                          const std::vector<std::array<float, 3>>& n, Vec3 com) {
  PointShellData s;
  s.points = p;
  s.normals = n;
  s.spacing = 1, s.coverage = 1, s.mass = 1, s.volume = 1, s.density = 1;
  s.center_of_mass = com;
  s.bbox_min = s.bbox_max = {p[0][0], p[0][1], p[0][2]};
  vs_pointshell_node root{};
  root.count = uint32_t(p.size());
  root.radius = 1e3f;
  s.nodes = {root};
  return s;
}

void open_scene(Scene& sc) {
  ASSERT_EQ(vs_voxmap_open(sc.map_bytes.data(), sc.map_bytes.size(), VS_VERIFY_PAYLOAD, &sc.map), VS_OK);
  ASSERT_EQ(vs_pointshell_open(sc.shell_bytes.data(), sc.shell_bytes.size(), VS_VERIFY_PAYLOAD, &sc.shell),
            VS_OK);
  if (g_attach_blocks) {
    sc.blocks.resize(vs_pointshell_blocks_size(&sc.shell));
    ASSERT_EQ(vs_pointshell_attach_blocks(&sc.shell, sc.blocks.data(), sc.blocks.size()), VS_OK);
  }
  if (g_attach_bricks) {
    sc.bricks.resize(vs_voxmap_bricks_size(&sc.map));
    ASSERT_EQ(vs_voxmap_attach_bricks(&sc.map, sc.bricks.data(), sc.bricks.size()), VS_OK);
  }
}

// `to` as a copy of the bytes of `from`, opened with the layouts asked for attached.
void open_like(const Scene& from, Scene& to, bool blocks, bool bricks) {
  to.map_bytes = from.map_bytes;
  to.shell_bytes = from.shell_bytes;
  g_attach_blocks = blocks, g_attach_bricks = bricks;
  open_scene(to);
  g_attach_blocks = g_attach_bricks = false;
}

// The box [-1, 1]^3 as a voxmap of voxel size h, and a ball of the radius (icosphere level) as a shell of
// that many points, opened.
void ball_in_box(Scene& sc, double h, uint32_t points, double radius, int level) {
  sc.map_bytes = voxmap_bytes(test::make_box({-1, -1, -1}, {1, 1, 1}), h);
  PointShellOptions o;
  o.points = points;
  auto shell = build_point_shell(test::make_icosphere({0, 0, 0}, radius, level), o);
  ASSERT_TRUE(shell.ok());
  sc.shell_bytes = encode_pointshell(shell.value());
  open_scene(sc);
}

// The kernel the tests ask for (vs_contact_params.kernel), and the one that then runs.
uint32_t g_kernel = VS_KERNEL_AUTO;
uint32_t kernel_in_effect() {
  const vs_voxmap map{};
  const vs_pointshell shell{};
  const vs_contact_params params{1, 0, 0, 0, g_kernel};
  return vs_contact_kernel_for(&map, &shell, &params);
}
uint32_t set_test_kernel(uint32_t kernel) {
  g_kernel = kernel;
  return kernel_in_effect();
}

vs_contact_result contact(const Scene& sc, vs_pose pose, double k, vs_depth_mode mode) {
  const vs_contact_params params{k, uint32_t(mode), 0, 0, g_kernel};
  vs_contact_result r;
  EXPECT_EQ(vs_contact_pair(&sc.map, &sc.shell, &pose, &params, &r), VS_OK);
  return r;
}

constexpr vs_pose kIdentity{{0, 0, 0}, {1, 0, 0, 0}};

// Every contact test runs with each kernel: the portable scalar one (double), and the SIMD one (float, where
// the CPU has it; elsewhere it is the scalar one again) over the file's layout, the shell's compact blocks,
// the voxmap's bricks, and both.
constexpr uint32_t kSimdBlocks = 3;  // the test's names for the SIMD kernel over the attached layouts
constexpr uint32_t kSimdBricks = 4;
constexpr uint32_t kSimdBlocksBricks = 5;
class Contact : public ::testing::TestWithParam<uint32_t> {
 protected:
  void SetUp() override {
    set_test_kernel(GetParam() >= kSimdBlocks ? uint32_t(VS_KERNEL_SIMD) : GetParam());
    g_attach_blocks = GetParam() == kSimdBlocks || GetParam() == kSimdBlocksBricks;
    g_attach_bricks = GetParam() == kSimdBricks || GetParam() == kSimdBlocksBricks;
  }
  void TearDown() override {
    set_test_kernel(VS_KERNEL_AUTO);
    g_attach_blocks = false;
    g_attach_bricks = false;
  }
};
INSTANTIATE_TEST_SUITE_P(Kernels, Contact,
                         ::testing::Values(uint32_t(VS_KERNEL_SCALAR), uint32_t(VS_KERNEL_SIMD), kSimdBlocks,
                                           kSimdBricks, kSimdBlocksBricks),
                         [](const ::testing::TestParamInfo<uint32_t>& i) {
                           return std::string(i.param == VS_KERNEL_SCALAR ? "scalar"
                                              : i.param == VS_KERNEL_SIMD ? "simd"
                                              : i.param == kSimdBlocks    ? "simd_blocks"
                                              : i.param == kSimdBricks    ? "simd_bricks"
                                                                          : "simd_blocks_bricks");
                         });

// Tolerance t for the double-precision kernel; float rounding (a few 1e-7 of the magnitude) for the SIMD one.
double tol(double t, double magnitude) {
  return kernel_in_effect() == VS_KERNEL_SIMD ? std::max(t, 2e-6 * (1 + std::fabs(magnitude))) : t;
}

// How far the shell's attached blocks may move a point (the largest block's rounding, scale / 2 per axis);
// 0 without blocks.
double block_slack(const vs_pointshell& shell) {
  double worst = 0;
  for (uint32_t b = 0; shell.blocks && b < shell.block_count; ++b)
    worst = std::max(worst, 0.5 * std::sqrt(3.0) * double(shell.blocks[b].scale));
  return worst;
}

// The shell that the blocks hold: the file's shell with every point and normal replaced by its rounding.
PointShellData as_blocks_hold(PointShellData s, const vs_pointshell& view) {
  for (size_t i = 0; i < s.points.size(); ++i) {
    const vs_pointshell_block& bk = view.blocks[i / 16];
    for (int a = 0; a < 3; ++a) {
      s.points[i][a] =
          float(double(bk.origin[a]) + double(bk.scale) * bk.q16[a][i % 16] + view.center_of_mass[a]);
      s.normals[i][a] = float(bk.n16[a][i % 16] / 32767.0);
    }
  }
  return s;
}

TEST_P(Contact, OnePointUnderAFaceHasTheClosedFormForceAndTorque) {
  Scene sc;
  sc.map_bytes = voxmap_bytes(test::make_box({-1, -1, -1}, {1, 1, 1}), 0.05);
  // A point 0.13 below the top face, off-center, with normal +z (it belongs to something resting on the box).
  const std::array<float, 3> p{0.21f, -0.17f, 0.87f};
  sc.shell_bytes = encode_pointshell(hand_shell({p}, {{0, 0, 1}}, {0.2, -0.1, 1.5}));
  open_scene(sc);
  const double depth = 1 - double(p[2]), k = 200;
  for (vs_depth_mode mode : {VS_DEPTH_NEAREST, VS_DEPTH_TRILINEAR}) {
    const vs_contact_result r = contact(sc, kIdentity, k, mode);
    EXPECT_EQ(r.contacts, 1u);
    EXPECT_NEAR(r.max_depth, depth, 1e-6);
    EXPECT_NEAR(r.force[0], 0, 1e-9);
    EXPECT_NEAR(r.force[1], 0, 1e-9);
    EXPECT_NEAR(r.force[2], k * depth, 1e-4);
    // (P - C) x F with C = (0.2, -0.1, 1.5), F = (0, 0, F).
    const double f = r.force[2];
    EXPECT_NEAR(r.torque[0], (double(p[1]) + 0.1) * f, tol(1e-9, f));
    EXPECT_NEAR(r.torque[1], -(double(p[0]) - 0.2) * f, tol(1e-9, f));
    EXPECT_NEAR(r.torque[2], 0, tol(1e-9, f));
  }
  // Outside the box: no force; beside the box within the band, evaluated but not in contact.
  const vs_contact_result r = contact(sc, vs_pose{{0, 0, 0.2}, {1, 0, 0, 0}}, k, VS_DEPTH_NEAREST);
  EXPECT_EQ(r.contacts, 0u);
  EXPECT_EQ(r.force[2], 0);
}

TEST_P(Contact, DepthFollowsTheTranslationLinearlyAndRotationRotatesIt) {
  Scene sc;
  sc.map_bytes = voxmap_bytes(test::make_box({-1, -1, -1}, {1, 1, 1}), 0.05);
  sc.shell_bytes = encode_pointshell(hand_shell({{0, 0, 0}}, {{0, 0, 1}}, {0, 0, 0}));
  open_scene(sc);
  // Slide the point down through the top face: depth grows as 1 - z, in both modes, to the tangent plane's
  // accuracy (exact here: the distance field is linear under a face).
  for (double z = 0.99; z > 0.7; z -= 0.0173) {
    for (vs_depth_mode mode : {VS_DEPTH_NEAREST, VS_DEPTH_TRILINEAR}) {
      const vs_contact_result r = contact(sc, vs_pose{{0.013, -0.021, z}, {1, 0, 0, 0}}, 1, mode);
      EXPECT_NEAR(r.force[2], 1 - z, 2e-6) << z;
    }
  }
  // The box is symmetric under a quarter turn about z: turning the shell's pose about the z axis turns the
  // force.
  Scene side;
  side.map_bytes = sc.map_bytes;
  side.shell_bytes = encode_pointshell(hand_shell({{0.3f, 0.1f, 0}}, {{0.6f, 0, 0.8f}}, {0, 0, 0}));
  open_scene(side);
  const vs_pose a{{0.2, 0.35, 0.8}, {1, 0, 0, 0}};
  const double s = std::sqrt(0.5);
  const vs_pose b{{-0.35, 0.2, 0.8}, {s, 0, 0, s}};  // a rotated by 90 degrees about z, the translation too
  const vs_contact_result ra = contact(side, a, 10, VS_DEPTH_NEAREST),
                          rb = contact(side, b, 10, VS_DEPTH_NEAREST);
  ASSERT_EQ(ra.contacts, 1u);
  EXPECT_NEAR(rb.force[0], -ra.force[1], 1e-6);
  EXPECT_NEAR(rb.force[1], ra.force[0], 1e-6);
  EXPECT_NEAR(rb.force[2], ra.force[2], 1e-6);
  EXPECT_NEAR(rb.torque[0], -ra.torque[1], 1e-6);
  EXPECT_NEAR(rb.torque[1], ra.torque[0], 1e-6);
  EXPECT_NEAR(rb.torque[2], ra.torque[2], 1e-6);
}

TEST_P(Contact, CubeShellPressedIntoAFace) {
  Scene sc;
  sc.map_bytes = voxmap_bytes(test::make_box({-1, -1, -1}, {1, 1, 1}), 0.04);
  PointShellOptions o;
  o.method = VS_SAMPLING_VOXEL;
  o.spacing = 0.02;  // clusters big enough to be tested and skipped
  // Tall enough that the clusters at its top leave the grid (the field cannot clear a large cluster inside
  // the grid: it stores no distance beyond its band).
  auto shell = build_point_shell(test::make_box({-0.3, -0.25, 0}, {0.3, 0.25, 0.8}), o);
  ASSERT_TRUE(shell.ok());
  sc.shell_bytes = encode_pointshell(shell.value());
  open_scene(sc);
  const double delta = 0.07, k = 50;
  size_t bottom = 0;
  for (size_t i = 0; i < shell->points.size(); ++i) bottom += shell->normals[i][2] == 1.0f;
  const vs_contact_result r = contact(sc, vs_pose{{0, 0, 1 - delta}, {1, 0, 0, 0}}, k, VS_DEPTH_NEAREST);
  // Every bottom point is exactly delta deep; side points push sideways only; nothing else is inside.
  EXPECT_NEAR(r.force[2], k * delta * double(bottom), 1e-4 * k * delta * double(bottom));
  EXPECT_NEAR(r.max_depth, delta, 1e-6 + block_slack(sc.shell));
  EXPECT_GE(r.contacts, bottom);
  // The clusters high above the face are skipped without touching their points.
  EXPECT_GT(r.skipped_clusters, 0u);
  EXPECT_LT(r.evaluated, shell->points.size());
  // Far away: the root is skipped and nothing is read.
  const vs_contact_result far = contact(sc, vs_pose{{10, 0, 0}, {1, 0, 0, 0}}, k, VS_DEPTH_NEAREST);
  EXPECT_EQ(far.evaluated, 0u);
  EXPECT_EQ(far.skipped_clusters, 1u);
  EXPECT_EQ(far.force[2], 0);
}

TEST_P(Contact, CullingNeverChangesTheResult) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  // The same scene with the hierarchy and with one flat leaf (nothing skipped) must agree exactly, for every
  // method.
  auto mesh = load_mesh(test::mesh_path("fandisk.off"));
  ASSERT_TRUE(mesh.ok());
  PointShellOptions o;
  o.points = 3000;
  auto shell = build_point_shell(test::make_icosphere({0, 0, 0}, 0.6, 3), o);
  ASSERT_TRUE(shell.ok());
  PointShellData flat = shell.value();
  vs_pointshell_node root = flat.nodes[0];
  root.child_count = 0;
  root.first_child = 0;
  flat.nodes = {root};
  for (vs_method method : {VS_METHOD_EXACT, VS_METHOD_CHAMFER, VS_METHOD_EDT}) {
    Scene a, b;
    a.map_bytes = b.map_bytes = voxmap_bytes(mesh.value(), 0.05, method);
    a.shell_bytes = encode_pointshell(shell.value());
    b.shell_bytes = encode_pointshell(flat);
    open_scene(a);
    open_scene(b);
    for (int t = 0; t < 40; ++t) {
      const double s = std::sin(0.3 * t), c = std::cos(0.3 * t);
      const vs_pose pose{{0.3 * c, 0.2 * s, 0.05 * t - 1}, {c, 0.3 * s, 0.1, -0.2 * s}};
      for (vs_depth_mode mode : {VS_DEPTH_NEAREST, VS_DEPTH_TRILINEAR}) {
        const vs_contact_result ra = contact(a, pose, 3, mode), rb = contact(b, pose, 3, mode);
        EXPECT_EQ(ra.contacts, rb.contacts) << method_name(method) << " " << t;
        for (int i = 0; i < 3; ++i) {
          // The SIMD kernel sums in float per 512 points, so a different split of the points rounds
          // differently.
          const double fs = std::fabs(rb.force[0]) + std::fabs(rb.force[1]) + std::fabs(rb.force[2]);
          const double ts = std::fabs(rb.torque[0]) + std::fabs(rb.torque[1]) + std::fabs(rb.torque[2]);
          EXPECT_NEAR(ra.force[i], rb.force[i], tol(1e-9 * (1 + std::fabs(rb.force[i])), fs));
          EXPECT_NEAR(ra.torque[i], rb.torque[i], tol(1e-9 * (1 + std::fabs(rb.torque[i])), ts));
        }
      }
    }
  }
}

// VS_CONTACT_REVERSE visits the clusters, runs and spans last to first: the same points, so the same counts
// and largest depth, and sums equal to the rounding of their order; with and without a point budget.
TEST_P(Contact, ReverseOrderGivesTheSameResult) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  auto mesh = load_mesh(test::mesh_path("fandisk.off"));
  ASSERT_TRUE(mesh.ok());
  PointShellOptions o;
  o.points = 3001;  // no multiple of 16: the last span and block are partial
  auto shell = build_point_shell(test::make_icosphere({0, 0, 0}, 0.6, 3), o);
  ASSERT_TRUE(shell.ok());
  ASSERT_GT(shell->nodes.size(), 8u);
  Scene sc;
  sc.map_bytes = voxmap_bytes(mesh.value(), 0.05, VS_METHOD_CHAMFER);
  sc.shell_bytes = encode_pointshell(shell.value());
  open_scene(sc);
  int touching = 0;
  for (int t = 0; t < 40; ++t) {
    const double s = std::sin(0.3 * t), c = std::cos(0.3 * t);
    const vs_pose pose{{0.3 * c, 0.2 * s, 0.05 * t - 1}, {c, 0.3 * s, 0.1, -0.2 * s}};
    for (vs_depth_mode mode : {VS_DEPTH_NEAREST, VS_DEPTH_TRILINEAR})
      for (uint32_t budget : {0u, 500u}) {
        const vs_contact_params fwd{3, uint32_t(mode), budget, 0, g_kernel},
            rev{3, uint32_t(mode), budget, VS_CONTACT_REVERSE, g_kernel};
        vs_contact_result a, b;
        ASSERT_EQ(vs_contact_pair(&sc.map, &sc.shell, &pose, &fwd, &a), VS_OK);
        ASSERT_EQ(vs_contact_pair(&sc.map, &sc.shell, &pose, &rev, &b), VS_OK);
        touching += a.contacts > 0;
        EXPECT_EQ(a.contacts, b.contacts) << t;
        EXPECT_EQ(a.evaluated, b.evaluated) << t;
        EXPECT_EQ(a.skipped_clusters, b.skipped_clusters) << t;
        EXPECT_EQ(a.represented, b.represented) << t;
        EXPECT_EQ(a.max_depth, b.max_depth) << t;
        for (int i = 0; i < 3; ++i) {
          EXPECT_NEAR(a.force[i], b.force[i], 1e-12 * (1 + std::fabs(a.force[i]))) << t;
          EXPECT_NEAR(a.torque[i], b.torque[i], 1e-12 * (1 + std::fabs(a.torque[i]))) << t;
        }
      }
  }
  EXPECT_GT(touching, 20);
}

// The voxmap's clearance (vs_voxmap_attach_clearance): the same results, and a shell in the far exterior
// between two boxes, inside the grid but far from both, skipped whole (without it the walk must read it:
// the field stores no distance beyond its band, three voxels).
TEST_P(Contact, ClearanceSkipsTheFarExteriorAndChangesNothing) {
  TriangleMesh two = test::make_box({-3, -1, -1}, {-2.5, 1, 1});
  test::append(two, test::make_box({2.5, -1, -1}, {3, 1, 1}));
  PointShellOptions o;
  o.points = 2000;
  auto shell = build_point_shell(test::make_icosphere({0, 0, 0}, 0.5, 3), o);
  ASSERT_TRUE(shell.ok());
  Scene plain, cleared;
  plain.map_bytes = cleared.map_bytes = voxmap_bytes(two, 0.05, VS_METHOD_CHAMFER);
  plain.shell_bytes = cleared.shell_bytes = encode_pointshell(shell.value());
  open_scene(plain);
  open_scene(cleared);
  std::vector<uint8_t> cells(vs_voxmap_clearance_size(&cleared.map));
  EXPECT_EQ(vs_voxmap_attach_clearance(&cleared.map, cells.data(), cells.size() - 1),
            VS_ERR_INVALID_ARGUMENT);
  ASSERT_EQ(vs_voxmap_attach_clearance(&cleared.map, cells.data(), cells.size()), VS_OK);
  const vs_contact_result gap = contact(cleared, kIdentity, 10, VS_DEPTH_NEAREST);
  EXPECT_EQ(gap.skipped_clusters, 1u);  // the root
  EXPECT_EQ(gap.evaluated, 0u);
  // Without it no cluster there is clear by its center's depth (far exterior: at least the band, no more),
  // so every point is read (and found in the far exterior).
  EXPECT_EQ(contact(plain, kIdentity, 10, VS_DEPTH_NEAREST).skipped_clusters, 0u);
  int touching = 0;
  for (int t = 0; t < 30; ++t) {
    const double s = std::sin(0.4 * t), c = std::cos(0.4 * t);
    const vs_pose pose{{2.4 * s, 0.3 * c, 0.2 * s}, {c, 0.2 * s, 0.1, 0.3 * c}};
    for (vs_depth_mode mode : {VS_DEPTH_NEAREST, VS_DEPTH_TRILINEAR}) {
      const vs_contact_result a = contact(plain, pose, 3, mode), b = contact(cleared, pose, 3, mode);
      touching += a.contacts > 0;
      EXPECT_EQ(a.contacts, b.contacts) << t;
      EXPECT_EQ(a.evaluated, b.evaluated) << t;
      EXPECT_EQ(a.max_depth, b.max_depth) << t;
      const double fs = std::fabs(a.force[0]) + std::fabs(a.force[1]) + std::fabs(a.force[2]);
      const double ts = std::fabs(a.torque[0]) + std::fabs(a.torque[1]) + std::fabs(a.torque[2]);
      for (int i = 0; i < 3; ++i) {
        // Other runs of points: the SIMD kernel's float sums per 512 points round differently.
        EXPECT_NEAR(a.force[i], b.force[i], tol(1e-9 * (1 + std::fabs(a.force[i])), fs)) << t;
        EXPECT_NEAR(a.torque[i], b.torque[i], tol(1e-9 * (1 + std::fabs(a.torque[i])), ts)) << t;
      }
    }
  }
  EXPECT_GT(touching, 10);
}

TEST_P(Contact, DepthSaturatesAtTheStoredBand) {
  Scene sc;
  sc.map_bytes =
      voxmap_bytes(test::make_box({-1, -1, -1}, {1, 1, 1}), 0.05, VS_METHOD_EXACT, 4);  // 4 voxels deep
  sc.shell_bytes = encode_pointshell(hand_shell({{0, 0, 0}}, {{0, 0, 1}}, {0, 0, 0}));
  open_scene(sc);
  double last = 0;
  for (double z = 0.99; z > -0.5; z -= 0.05) {
    const vs_contact_result r = contact(sc, vs_pose{{0.01, 0.02, z}, {1, 0, 0, 0}}, 1, VS_DEPTH_TRILINEAR);
    EXPECT_LE(r.max_depth, 4 * 0.05 * (1 + 1e-6));  // the band, as stored in float
    EXPECT_GE(r.force[2], last - 1e-9);             // deeper never means less
    last = r.force[2];
  }
  EXPECT_NEAR(last, 0.2, 1e-6);
}

TEST_P(Contact, BadArgumentsAreRefused) {
  Scene sc;
  sc.map_bytes = voxmap_bytes(test::make_box({-1, -1, -1}, {1, 1, 1}), 0.1);
  sc.shell_bytes = encode_pointshell(hand_shell({{0, 0, 0}}, {{0, 0, 1}}, {0, 0, 0}));
  open_scene(sc);
  vs_contact_result r;
  const vs_contact_params ok{1, VS_DEPTH_NEAREST, 0, 0, g_kernel};
  vs_pose nan_pose = kIdentity;
  nan_pose.p[1] = NAN;
  EXPECT_EQ(vs_contact_pair(&sc.map, &sc.shell, &nan_pose, &ok, &r), VS_ERR_INVALID_ARGUMENT);
  const vs_pose zero_q{{0, 0, 0}, {0, 0, 0, 0}};
  EXPECT_EQ(vs_contact_pair(&sc.map, &sc.shell, &zero_q, &ok, &r), VS_ERR_INVALID_ARGUMENT);
  const vs_contact_params bad_k{-1, VS_DEPTH_NEAREST, 0, 0, g_kernel}, bad_mode{1, 7, 0, 0, g_kernel};
  EXPECT_EQ(vs_contact_pair(&sc.map, &sc.shell, &kIdentity, &bad_k, &r), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(vs_contact_pair(&sc.map, &sc.shell, &kIdentity, &bad_mode, &r), VS_ERR_INVALID_ARGUMENT);
  const vs_contact_params bad_flags{1, VS_DEPTH_NEAREST, 0, VS_CONTACT_REVERSE << 1, g_kernel};
  EXPECT_EQ(vs_contact_pair(&sc.map, &sc.shell, &kIdentity, &bad_flags, &r), VS_ERR_INVALID_ARGUMENT);
  const vs_contact_params bad_kernel{1, VS_DEPTH_NEAREST, 0, 0, VS_KERNEL_SIMD + 1};
  EXPECT_EQ(vs_contact_pair(&sc.map, &sc.shell, &kIdentity, &bad_kernel, &r), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(vs_contact_pair(nullptr, &sc.shell, &kIdentity, &ok, &r), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(r.contacts, 0u);
  EXPECT_EQ(vs_contact_pair(&sc.map, &sc.shell, &kIdentity, &ok, nullptr), VS_ERR_INVALID_ARGUMENT);
  // A non-unit quaternion is normalised: the same as the unit one.
  const vs_pose scaled{{0, 0, 0.9}, {3, 0, 0, 0}};
  const vs_contact_result a = contact(sc, scaled, 1, VS_DEPTH_NEAREST),
                          b = contact(sc, vs_pose{{0, 0, 0.9}, {1, 0, 0, 0}}, 1, VS_DEPTH_NEAREST);
  EXPECT_EQ(a.force[2], b.force[2]);
}

}  // namespace
// Under a point budget the walk stops at the deepest level that fits: at most about `budget` point reads, the
// rest stood in for by representatives; a budget that covers everything changes nothing; the force stays
// close to the full one and improves as the budget grows.
TEST_P(Contact, PointBudgetGoesCoarseToFine) {
  Scene sc;
  ball_in_box(sc, 0.04, 20000, 0.3, 4);
  if (HasFatalFailure()) return;
  // The ball half sunk through the top face: about half its points in contact.
  const vs_pose pose{{0.05, -0.02, 1.0}, {1, 0, 0, 0}};
  auto run = [&](uint32_t budget) {
    const vs_contact_params params{100, uint32_t(VS_DEPTH_NEAREST), budget, 0, g_kernel};
    vs_contact_result r;
    EXPECT_EQ(vs_contact_pair(&sc.map, &sc.shell, &pose, &params, &r), VS_OK);
    return r;
  };
  const vs_contact_result full = run(0);
  ASSERT_GT(full.contacts, 5000u);
  EXPECT_EQ(full.represented, 0u);
  const vs_contact_result ample = run(sc.shell.point_count);
  EXPECT_EQ(ample.represented, 0u);
  EXPECT_EQ(ample.contacts, full.contacts);
  EXPECT_EQ(ample.force[2], full.force[2]);
  double last_error = HUGE_VAL;
  for (uint32_t budget : {64u, 512u, 4096u}) {
    const vs_contact_result r = run(budget);
    EXPECT_GT(r.represented, 0u) << budget;
    EXPECT_LE(r.evaluated, budget) << budget;
    // The representatives stand for the points they replace: the force's size and direction hold.
    const double err = std::fabs(r.force[2] - full.force[2]) / full.force[2];
    EXPECT_LT(err, budget >= 512 ? 0.1 : 0.3) << budget;
    EXPECT_LT(std::fabs(r.force[0]), 0.1 * full.force[2]) << budget;
    EXPECT_LE(err, last_error + 0.02) << budget;
    last_error = err;
  }
}

// A scene of two voxmaps and two shells posed in the world: each shell's wrench is the sum over voxmaps of
// its pairs in the world frame; a moved voxmap moves the answer with it; far pairs are culled before any
// point read.
TEST_P(Contact, SceneSumsPosedPairsAndCullsFarOnes) {
  Scene box, ball;
  box.map_bytes = voxmap_bytes(test::make_box({-1, -1, -1}, {1, 1, 1}), 0.05);
  PointShellOptions o;
  o.points = 2000;
  auto shell = build_point_shell(test::make_icosphere({0, 0, 0}, 0.3, 3), o);
  ASSERT_TRUE(shell.ok());
  box.shell_bytes = ball.shell_bytes = encode_pointshell(shell.value());
  ball.map_bytes = box.map_bytes;
  open_scene(box);
  open_scene(ball);
  const double s = std::sqrt(0.5);
  // Voxmap 0 at the origin; voxmap 1 turned a quarter about z and moved far along x.
  const vs_voxmap* maps[2] = {&box.map, &box.map};
  const vs_pose map_poses[2] = {{{0, 0, 0}, {1, 0, 0, 0}}, {{10, 0, 0}, {s, 0, 0, s}}};
  // Shell 0 sunk into the top of voxmap 0; shell 1 sunk into the +y face of voxmap 1 (its local +x face).
  const vs_pointshell* shells[2] = {&box.shell, &ball.shell};
  const vs_pose shell_poses[2] = {{{0.1, 0, 1.1}, {1, 0, 0, 0}}, {{10.05, 1.1, 0.02}, {1, 0, 0, 0}}};
  const vs_contact_params params{50, VS_DEPTH_NEAREST, 0, 0, g_kernel};
  vs_contact_result res[2];
  uint32_t culled = 99;
  ASSERT_EQ(vs_contact_scene(maps, map_poses, 2, shells, shell_poses, 2, &params, res, &culled), VS_OK);
  EXPECT_EQ(culled, 2u);  // shell 0 is 10 away from voxmap 1, shell 1 from voxmap 0
  // Shell 0 against voxmap 0 alone, as a plain pair (identity map pose).
  const vs_contact_result a = contact(box, shell_poses[0], 50, VS_DEPTH_NEAREST);
  EXPECT_EQ(res[0].contacts, a.contacts);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(res[0].force[i], a.force[i], 1e-9 * (1 + std::fabs(a.force[i])));
  EXPECT_GT(res[0].force[2], 0);
  // Shell 1 is pushed out along +y in the world: the rotated voxmap's face.
  ASSERT_GT(res[1].contacts, 0u);
  EXPECT_GT(res[1].force[1], 0);
  EXPECT_NEAR(res[1].force[0], 0, 0.05 * res[1].force[1]);
  EXPECT_NEAR(res[1].force[2], 0, 0.05 * res[1].force[1]);
  // The same pair expressed with the voxmap at the origin (the shell's pose brought into its frame) agrees.
  const vs_pose local{{1.1, 10 - 10.05, 0.02}, {s, 0, 0, -s}};
  const vs_contact_result b = contact(ball, local, 50, VS_DEPTH_NEAREST);
  EXPECT_EQ(b.contacts, res[1].contacts);
  EXPECT_NEAR(b.force[0], res[1].force[1], tol(1e-9, b.force[0]) + 1e-6 * std::fabs(b.force[0]));
  // Bad input is refused.
  EXPECT_EQ(vs_contact_scene(maps, map_poses, 2, shells, shell_poses, 2, &params, nullptr, nullptr),
            VS_ERR_INVALID_ARGUMENT);
}

// The subtrees threads share: disjoint, together every point once, as many as asked where the hierarchy has
// them; their contacts sum to the whole shell's.
TEST(ContactKernels, SubtreesPartitionTheShellAndSumToThePair) {
  Scene sc;
  ball_in_box(sc, 0.05, 5000, 0.4, 3);
  if (HasFatalFailure()) return;
  for (uint32_t want : {1u, 4u, 16u, 64u, 1000000u}) {
    const uint32_t n = vs_pointshell_subtrees(&sc.shell, want, nullptr, 0);
    std::vector<uint32_t> nodes(n);
    ASSERT_EQ(vs_pointshell_subtrees(&sc.shell, want, nodes.data(), n), n);
    EXPECT_TRUE(n >= want || want > sc.shell.node_count) << want;
    std::vector<int> seen(sc.shell.point_count, 0);
    for (uint32_t node : nodes) {
      const vs_pointshell_node& nd = sc.shell.nodes[node];
      for (uint32_t i = nd.first; i < nd.first + nd.count; ++i) ++seen[i];
    }
    for (uint32_t i = 0; i < sc.shell.point_count; ++i)
      ASSERT_EQ(seen[i], 1) << "point " << i << ", " << want;
    const vs_pose pose{{0.05, 0.02, 0.8}, {1, 0, 0, 0}};
    const vs_contact_params params{10, VS_DEPTH_NEAREST, 0, 0, g_kernel};
    vs_contact_result whole, sum{};
    ASSERT_EQ(vs_contact_pair(&sc.map, &sc.shell, &pose, &params, &whole), VS_OK);
    for (uint32_t node : nodes) {
      vs_contact_result r;
      ASSERT_EQ(vs_contact_subtree(&sc.map, &sc.shell, node, &pose, &params, &r), VS_OK);
      vs_contact_accumulate(&sum, &r);
    }
    EXPECT_EQ(sum.contacts, whole.contacts);
    EXPECT_GT(whole.contacts, 0u);
    EXPECT_NEAR(sum.force[2], whole.force[2], 1e-4 * std::fabs(whole.force[2]));
  }
}

// The contact pool (the sim's, and bench runtime --threads's): for 1 to 4 threads and several voxmaps at
// once, each voxmap's result is vs_contact_pair()'s, a null voxmap gives zero; what it cannot do is refused.
TEST(ContactPool, EachVoxmapGetsThePairsResult) {
  Scene sc;
  ball_in_box(sc, 0.05, 5000, 0.4, 3);
  if (HasFatalFailure()) return;
  const vs_voxmap* maps[3] = {&sc.map, nullptr, &sc.map};
  const vs_pose poses[3] = {{{0.05, 0.02, 0.8}, {1, 0, 0, 0}},
                            {{0, 0, 0}, {1, 0, 0, 0}},
                            {{-0.7, 0.1, 0.3}, {std::sqrt(0.5), 0, std::sqrt(0.5), 0}}};
  const vs_contact_params params{10, VS_DEPTH_TRILINEAR, 0, 0, g_kernel};
  vs_contact_result want[3];
  for (int m : {0, 2}) ASSERT_EQ(vs_contact_pair(&sc.map, &sc.shell, &poses[m], &params, &want[m]), VS_OK);
  ASSERT_GT(want[0].contacts, 0u);
  ASSERT_GT(want[2].contacts, 0u);
  for (uint32_t threads : {1u, 2u, 3u, 4u}) {
    vs_contact_pool* pool = nullptr;
    ASSERT_EQ(vs_contact_pool_create(&sc.shell, threads, &pool), VS_OK);
    EXPECT_EQ(vs_contact_pool_threads(pool), threads);
    for (int run = 0; run < 20; ++run) {
      vs_contact_result got[3];
      vs_contact_params p = params;
      p.flags =
          run & 1 ? VS_CONTACT_REVERSE : 0;  // the subtrees last to first every other run, as vs_sim does
      ASSERT_EQ(vs_contact_pool_run(pool, maps, poses, 3, &p, got), VS_OK);
      EXPECT_EQ(got[1].contacts, 0u);
      EXPECT_EQ(got[1].force[2], 0.0);
      for (int m : {0, 2}) {
        ASSERT_EQ(got[m].contacts, want[m].contacts) << threads << " threads, voxmap " << m;
        EXPECT_EQ(got[m].max_depth, want[m].max_depth);
        for (int a = 0; a < 3; ++a) {
          EXPECT_NEAR(got[m].force[a], want[m].force[a], 1e-4 * (1e-3 + std::fabs(want[m].force[a])));
          EXPECT_NEAR(got[m].torque[a], want[m].torque[a], 1e-4 * (1e-3 + std::fabs(want[m].torque[a])));
        }
      }
    }
    // A point budget is a whole-shell walk, and more voxmaps than the pool holds: refused, outputs zeroed.
    vs_contact_result got[3];
    const vs_contact_params budget{10, VS_DEPTH_NEAREST, 100, 0, g_kernel};
    EXPECT_EQ(vs_contact_pool_run(pool, maps, poses, 3, &budget, got), VS_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(got[0].contacts, 0u);
    EXPECT_EQ(vs_contact_pool_run(pool, maps, poses, VS_CONTACT_POOL_MAX_VOXMAPS + 1, &params, got),
              VS_ERR_INVALID_ARGUMENT);
    vs_contact_pool_destroy(pool);
  }
  vs_contact_pool* pool = nullptr;
  EXPECT_EQ(vs_contact_pool_create(&sc.shell, 0, &pool), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(vs_contact_pool_create(&sc.shell, 257, &pool), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(vs_contact_pool_create(nullptr, 2, &pool), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(pool, nullptr);
  vs_contact_pool_destroy(nullptr);
}

// Bricks of each encoding a voxmap can have: its own, and int16 ones of an f32 voxmap (rounded to the codes
// the i16 file encoding would store, values above the far exterior kept above its code).
TEST(VoxmapBricks, HoldEveryVoxelWhereTheHeaderSays) {
  VoxelizeOptions o;
  o.voxel_size = 0.09;  // odd dimensions: every brick and tile count rounds up, so padding is checked too
  o.method = VS_METHOD_CHAMFER;
  auto vm = voxelize(test::make_box({-0.41, -0.4, -0.3}, {0.5, 0.4, 0.3}), o);
  ASSERT_TRUE(vm.ok());
  const std::string i16_bytes = encode_voxmap(vm.value(), VS_ENCODING_I16);
  vs_voxmap i16_file;  // the codes `voxelize --encoding i16` stores
  ASSERT_EQ(vs_voxmap_open(i16_bytes.data(), i16_bytes.size(), 0, &i16_file), VS_OK);
  const struct {
    vs_encoding file, bricks;
  } cases[] = {{VS_ENCODING_F32, VS_ENCODING_F32},
               {VS_ENCODING_I16, VS_ENCODING_I16},
               {VS_ENCODING_F32, VS_ENCODING_I16}};
  for (const auto& c : cases) {
    const std::string bytes = encode_voxmap(vm.value(), c.file);
    const bool rounded = c.file != c.bricks;
    vs_voxmap m;
    ASSERT_EQ(vs_voxmap_open(bytes.data(), bytes.size(), 0, &m), VS_OK);
    ASSERT_TRUE(m.dims[0] % 4 && m.dims[1] % 4 && m.dims[2] % 2)
        << m.dims[0] << " " << m.dims[1] << " " << m.dims[2];
    const size_t size = vs_voxmap_bricks_size_as(&m, c.bricks);
    if (!rounded) {
      EXPECT_EQ(size, vs_voxmap_bricks_size(&m));
    }
    std::vector<unsigned char> mem(size + 1);
    EXPECT_EQ(vs_voxmap_attach_bricks_as(&m, c.bricks, mem.data() + 1, size - 1), VS_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(m.bricks, nullptr);
    ASSERT_EQ(vs_voxmap_attach_bricks_as(&m, c.bricks, mem.data() + 1, size), VS_OK);  // unaligned memory
    ASSERT_EQ(reinterpret_cast<uintptr_t>(m.bricks) % 4096, 0u);                       // a tile a page
    EXPECT_EQ(m.bricks_encoding, uint32_t(c.bricks));
    EXPECT_EQ(m.bricks_scale, rounded ? i16_file.value_scale : m.value_scale);
    if (rounded) {
      EXPECT_GT(m.bricks_error, 0);
      EXPECT_LE(m.bricks_error, m.bricks_scale);  // half a code, or one just above the far exterior
    } else {
      EXPECT_EQ(m.bricks_error, 0);
    }
    // f32: 4 x 2 x 2 floats a brick; i16: 4 x 4 x 2 stored values; 4 x 4 x 4 bricks a tile of 4 KiB.
    const bool i16 = c.bricks == VS_ENCODING_I16;
    const uint32_t by = i16 ? 4 : 2;  // a brick's rows
    const uint32_t tx = (m.dims[0] + 15) / 16, ty = (m.dims[1] + 4 * by - 1) / (4 * by),
                   tz = (m.dims[2] + 7) / 8;
    auto code_at = [&](uint32_t i, uint32_t j, uint32_t k) {
      const uint64_t tile = (uint64_t(k / 8) * ty + j / (4 * by)) * tx + i / 16;
      const uint64_t brick = tile * 64 + (k / 2 % 4) * 16 + (j / by % 4) * 4 + i / 4 % 4;
      if (!i16)
        return double(static_cast<const float*>(m.bricks)[brick * 16 + i % 4 + 4 * (j % 2) + 8 * (k % 2)]);
      return double(static_cast<const int16_t*>(m.bricks)[brick * 32 + i % 4 + 4 * (j % 4) + 16 * (k % 2)]);
    };
    const double far_code = std::nearbyint(m.value_min / m.bricks_scale);
    double largest = 0;
    for (uint32_t k = 0; k < 8 * tz; ++k)
      for (uint32_t j = 0; j < 4 * by * ty; ++j)
        for (uint32_t i = 0; i < 16 * tx; ++i) {
          const bool inside = i < m.dims[0] && j < m.dims[1] && k < m.dims[2];
          // Padding reads as the far exterior's stored value.
          const double far = i16 ? far_code * m.bricks_scale : m.value_min;
          const double want = inside ? double(vs_voxmap_value(&m, i, j, k)) : far;
          const double held = i16 ? code_at(i, j, k) * m.bricks_scale : code_at(i, j, k);
          if (!rounded) {
            ASSERT_NEAR(held, want, 1e-6 * (1 + std::fabs(want))) << i << " " << j << " " << k << " " << i16;
            continue;
          }
          if (!inside) {
            ASSERT_EQ(code_at(i, j, k), far_code);
            continue;
          }
          largest = std::max(largest, std::fabs(held - want));
          // The i16 file's code, but never the far exterior's for a value above it.
          const double file_code = std::round(vs_voxmap_value(&i16_file, i, j, k) / i16_file.value_scale);
          if (want > double(float(m.value_min))) {  // the far exterior as the kernels read an f32 voxmap
            ASSERT_GT(code_at(i, j, k), far_code) << i << " " << j << " " << k;
            ASSERT_EQ(code_at(i, j, k), std::max(file_code, far_code + 1)) << i << " " << j << " " << k;
          } else {
            ASSERT_EQ(code_at(i, j, k), far_code);
          }
        }
    if (rounded) {
      EXPECT_NEAR(largest, m.bricks_error, 1e-12);
    }
  }
  // Float bricks of an i16 voxmap would only be larger: refused.
  std::vector<unsigned char> mem(vs_voxmap_bricks_size_as(&i16_file, VS_ENCODING_F32));
  EXPECT_EQ(vs_voxmap_attach_bricks_as(&i16_file, VS_ENCODING_F32, mem.data(), mem.size()),
            VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(vs_voxmap_attach_bricks_as(&i16_file, vs_encoding(7), mem.data(), mem.size()),
            VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(vs_voxmap_bricks_size_as(&i16_file, vs_encoding(7)), 0u);
}

// A map whose far exterior is its largest value (value_min = value_max = 1 mm, above most of the values): no
// file can say so (the reader refuses such a header), but a caller can fill the struct itself. Every code is
// the far exterior's, 32767, and the rounding says how far the values are from it; nothing wraps around.
TEST(VoxmapBricks, RoundedBricksOfAHeaderPastEveryCode) {
  VoxelizeOptions o;
  o.voxel_size = 0.1;
  o.method = VS_METHOD_CHAMFER;
  auto vm = voxelize(test::make_box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}), o);
  ASSERT_TRUE(vm.ok());
  std::string bytes = encode_voxmap(vm.value(), VS_ENCODING_F32);
  const double mm = 1e-3;
  {
    std::string tampered = bytes;
    auto* t = reinterpret_cast<unsigned char*>(tampered.data());
    std::memcpy(t + VS_VXM_OFF_VALUE_MIN, &mm, sizeof mm);
    std::memcpy(t + VS_VXM_OFF_VALUE_MAX, &mm, sizeof mm);
    uint32_t header_size;
    std::memcpy(&header_size, t + VS_VXM_OFF_HEADER_SIZE, sizeof header_size);
    const uint64_t hash = vs_vxm_header_hash(t, header_size);
    std::memcpy(t + VS_VXM_OFF_HEADER_HASH, &hash, sizeof hash);
    vs_voxmap refused;
    EXPECT_EQ(vs_voxmap_open(tampered.data(), tampered.size(), 0, &refused), VS_ERR_BAD_HEADER);
  }
  vs_voxmap m;
  ASSERT_EQ(vs_voxmap_open(bytes.data(), bytes.size(), 0, &m), VS_OK);
  m.value_min = mm;
  m.value_max = mm;
  std::vector<unsigned char> mem(vs_voxmap_bricks_size_as(&m, VS_ENCODING_I16));
  ASSERT_EQ(vs_voxmap_attach_bricks_as(&m, VS_ENCODING_I16, mem.data(), mem.size()), VS_OK);
  EXPECT_DOUBLE_EQ(m.bricks_scale, mm / 32767);
  const auto* codes = static_cast<const int16_t*>(m.bricks);
  double deepest = 0;
  for (uint32_t k = 0; k < m.dims[2]; ++k)
    for (uint32_t j = 0; j < m.dims[1]; ++j)
      for (uint32_t i = 0; i < m.dims[0]; ++i)
        deepest = std::max(deepest, double(vs_voxmap_value(&m, i, j, k)));
  ASSERT_GT(deepest, 2 * mm);
  for (size_t v = 0; v < mem.size() / 2 - 4096; ++v) ASSERT_EQ(codes[v], 32767) << v;
  EXPECT_NEAR(m.bricks_error, deepest - mm, 1e-9);
}

// Bricks only where the kernel can index them: their y and z strides (in tiles) and y >> 4, z >> 4 in
// 15 bits; headers only, nothing is read.
TEST(VoxmapBricks, OnlyWhereTheKernelCanIndexThem) {
  const float dummy = 0;
  auto map_of = [&](uint32_t x, uint32_t y, uint32_t z, vs_encoding enc) {
    vs_voxmap m{};
    m.dims[0] = x, m.dims[1] = y, m.dims[2] = z;
    m.voxel_count = uint64_t(x) * y * z;
    m.encoding = enc;
    m.value_scale = 1, m.value_max = 1, m.voxel_size = 1;
    m.values = reinterpret_cast<const unsigned char*>(&dummy);
    return m;
  };
  const struct {
    uint32_t x, y, z;
    vs_encoding enc;
    bool fits;
  } cases[] = {
      {2000, 2000, 20, VS_ENCODING_I16, true},   // z stride 125 * 125 tiles
      {3000, 3000, 20, VS_ENCODING_I16, false},  // 188 * 188
      {3000, 3000, 16, VS_ENCODING_I16, true},   // z >> 4 is always 0: its stride unused
      {2000, 2000, 20, VS_ENCODING_F32, false},  // 2 * 125 * 250
      {1400, 1400, 20, VS_ENCODING_F32, true},   // 2 * 88 * 175
      {600000, 16, 1, VS_ENCODING_I16, true},    // y's stride unused
      {600000, 17, 1, VS_ENCODING_I16, false},   // 37,500 tiles
      {16, 600000, 1, VS_ENCODING_I16, false},   // y >> 4 beyond 15 bits
      {16, 524288, 1, VS_ENCODING_I16, true},
      {4096, 4096, 4096, VS_ENCODING_I16, false},  // 2^31 values and more
  };
  for (const auto& c : cases) {
    vs_voxmap m = map_of(c.x, c.y, c.z, c.enc);
    const size_t size = vs_voxmap_bricks_size(&m);
    EXPECT_EQ(size != 0, c.fits) << c.x << " " << c.y << " " << c.z << " " << c.enc;
    if (c.fits) continue;
    std::vector<unsigned char> mem(8192);
    EXPECT_EQ(vs_voxmap_attach_bricks(&m, mem.data(), mem.size()), VS_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(m.bricks, nullptr);
  }
}

// Each cell's clearance is the chessboard distance (in cells, at most 255) to the nearest cell with a voxel
// above the far exterior, by brute force; for both encodings, odd dimensions (partial cells).
TEST(VoxmapClearance, IsTheCellDistanceToWhatTheKernelsRead) {
  VoxelizeOptions o;
  o.voxel_size = 0.03;
  o.method = VS_METHOD_CHAMFER;
  o.band_out = 2;
  TriangleMesh mesh = test::make_box({-1.2, -0.3, -0.2}, {-0.9, 0.4, 0.2});
  test::append(mesh, test::make_icosphere({0.8, 0.1, 0}, 0.3, 2));
  auto vm = voxelize(mesh, o);
  ASSERT_TRUE(vm.ok());
  for (vs_encoding enc : {VS_ENCODING_F32, VS_ENCODING_I16}) {
    const std::string bytes = encode_voxmap(vm.value(), enc);
    vs_voxmap m;
    ASSERT_EQ(vs_voxmap_open(bytes.data(), bytes.size(), 0, &m), VS_OK);
    constexpr uint32_t C = VS_CLEARANCE_CELL;
    const uint32_t n[3] = {(m.dims[0] + C - 1) / C, (m.dims[1] + C - 1) / C, (m.dims[2] + C - 1) / C};
    ASSERT_TRUE(m.dims[0] % C || m.dims[1] % C || m.dims[2] % C);
    ASSERT_EQ(vs_voxmap_clearance_size(&m), size_t(n[0]) * n[1] * n[2]);
    std::vector<uint8_t> cells(vs_voxmap_clearance_size(&m));
    ASSERT_EQ(vs_voxmap_attach_clearance(&m, cells.data(), cells.size()), VS_OK);
    ASSERT_EQ(m.clearance, cells.data());
    // The far exterior as read: value_min, or for i16 its nearest code.
    const double far =
        enc == VS_ENCODING_I16 ? std::nearbyint(m.value_min / m.value_scale) * m.value_scale : m.value_min;
    std::vector<uint8_t> near(cells.size(), 0);
    for (uint32_t k = 0; k < m.dims[2]; ++k)
      for (uint32_t j = 0; j < m.dims[1]; ++j)
        for (uint32_t i = 0; i < m.dims[0]; ++i)
          if (double(vs_voxmap_value(&m, i, j, k)) > far + 1e-6 * (1 + std::fabs(far)))
            near[(k / C * n[1] + j / C) * n[0] + i / C] = 1;
    size_t zeros = 0, far_cells = 0;
    for (uint32_t z = 0; z < n[2]; ++z)
      for (uint32_t y = 0; y < n[1]; ++y)
        for (uint32_t x = 0; x < n[0]; ++x) {
          uint32_t want = 255;
          for (uint32_t Z = 0; Z < n[2]; ++Z)
            for (uint32_t Y = 0; Y < n[1]; ++Y)
              for (uint32_t X = 0; X < n[0]; ++X)
                if (near[(Z * n[1] + Y) * n[0] + X]) {
                  const uint32_t d =
                      std::max({x > X ? x - X : X - x, y > Y ? y - Y : Y - y, z > Z ? z - Z : Z - z});
                  want = std::min(want, d);
                }
          const uint8_t got = cells[(z * n[1] + y) * n[0] + x];
          ASSERT_EQ(got, want) << x << " " << y << " " << z << " enc " << enc;
          zeros += got == 0, far_cells += got >= 2;
        }
    EXPECT_GT(zeros, 0u);
    EXPECT_GT(far_cells, 0u);  // the gap between the two shapes
  }
}

// An i16 voxmap whose scale float cannot carry in codes (a hostile header: value_scale 1e-45, the voxel size
// 5e43 codes, beyond float): with its bricks attached the kernel reads the plain layout instead, the same
// finite sums.
TEST(VoxmapBricks, AScaleTooSmallForCodesReadsThePlainLayout) {
  std::string bytes = [] {
    VoxelizeOptions o;
    o.voxel_size = 0.05;
    o.method = VS_METHOD_CHAMFER;
    auto vm = voxelize(test::make_box({-1, -1, -1}, {1, 1, 1}), o);
    EXPECT_TRUE(vm.ok());
    return encode_voxmap(vm.value(), VS_ENCODING_I16);
  }();
  const double tiny = 1e-45;
  auto* h = reinterpret_cast<unsigned char*>(bytes.data());
  std::memcpy(h + VS_VXM_OFF_VALUE_SCALE, &tiny, sizeof tiny);  // little-endian hosts (the tests' own)
  uint32_t header_size;
  std::memcpy(&header_size, h + VS_VXM_OFF_HEADER_SIZE, sizeof header_size);
  const uint64_t hash = vs_vxm_header_hash(h, header_size);
  std::memcpy(h + VS_VXM_OFF_HEADER_HASH, &hash, sizeof hash);
  vs_voxmap plain, bricked;
  ASSERT_EQ(vs_voxmap_open(bytes.data(), bytes.size(), 0, &plain), VS_OK);
  bricked = plain;
  std::vector<unsigned char> mem(vs_voxmap_bricks_size(&bricked));
  ASSERT_EQ(vs_voxmap_attach_bricks(&bricked, mem.data(), mem.size()), VS_OK);
  PointShellOptions po;
  po.points = 500;
  auto shell = build_point_shell(test::make_icosphere({0, 0, 0}, 0.5, 2), po);
  ASSERT_TRUE(shell.ok());
  const std::string sb = encode_pointshell(shell.value());
  vs_pointshell s;
  ASSERT_EQ(vs_pointshell_open(sb.data(), sb.size(), 0, &s), VS_OK);
  set_test_kernel(VS_KERNEL_SIMD);
  for (vs_depth_mode mode : {VS_DEPTH_NEAREST, VS_DEPTH_TRILINEAR}) {
    const vs_contact_params params{1e30, uint32_t(mode), 0, 0, g_kernel};
    const vs_pose pose{{0.6, 0.1, 0}, {1, 0, 0, 0}};
    vs_contact_result a, b;
    ASSERT_EQ(vs_contact_pair(&plain, &s, &pose, &params, &a), VS_OK);
    ASSERT_EQ(vs_contact_pair(&bricked, &s, &pose, &params, &b), VS_OK);
    EXPECT_GT(a.contacts, 0u);
    EXPECT_EQ(a.contacts, b.contacts);
    EXPECT_EQ(a.max_depth, b.max_depth);
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(std::isfinite(b.force[i]) && std::isfinite(b.torque[i]));
      EXPECT_EQ(a.force[i], b.force[i]);
      EXPECT_EQ(a.torque[i], b.torque[i]);
    }
  }
  set_test_kernel(VS_KERNEL_AUTO);
}

TEST(PointShellBlocks, HoldEveryPointWithinItsBlocksRounding) {
  PointShellOptions o;
  o.points = 1001;
  auto shell = build_point_shell(test::make_icosphere({0.3, -0.2, 0.1}, 0.5, 3), o);
  ASSERT_TRUE(shell.ok());
  Scene sc;
  sc.shell_bytes = encode_pointshell(shell.value());
  ASSERT_EQ(vs_pointshell_open(sc.shell_bytes.data(), sc.shell_bytes.size(), 0, &sc.shell), VS_OK);
  const uint32_t n = sc.shell.point_count;
  // Sixteen equal points: a block whose extent is zero along every axis. No file holds them (its hierarchy
  // spheres would not bound them), but a caller can fill the struct itself.
  std::vector<float> points(sc.shell.points, sc.shell.points + 3 * size_t(n));
  for (int k = 0; k < 16; ++k) std::copy_n(&points[3 * 16], 3, &points[3 * (16 + k)]);
  sc.shell.points = points.data();
  ASSERT_NE(n % 16, 0u);
  std::vector<unsigned char> mem(vs_pointshell_blocks_size(&sc.shell));
  EXPECT_EQ(vs_pointshell_attach_blocks(&sc.shell, mem.data(), mem.size() - 1), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(sc.shell.blocks, nullptr);
  ASSERT_EQ(vs_pointshell_attach_blocks(&sc.shell, mem.data(), mem.size()), VS_OK);
  ASSERT_EQ(sc.shell.block_count, (n + 15) / 16);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(sc.shell.blocks) % 64, 0u);
  for (uint32_t b = 0; b < sc.shell.block_count; ++b) {
    const vs_pointshell_block& bk = sc.shell.blocks[b];
    double extent = 0;  // the block's largest side, in double
    for (int a = 0; a < 3; ++a) {
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (uint32_t i = 16 * b; i < std::min(n, 16 * b + 16); ++i)
        lo = std::min(lo, double(sc.shell.points[3 * i + a])),
        hi = std::max(hi, double(sc.shell.points[3 * i + a]));
      extent = std::max(extent, hi - lo);
    }
    EXPECT_LE(double(bk.scale), extent / 65534 * (1 + 1e-5) + 1e-12) << b;
    for (uint32_t l = 0; l < 16; ++l) {
      const uint32_t i = 16 * b + l;
      for (int a = 0; a < 3; ++a) {
        if (i >= n) {  // past the last point: zero, so that a stray lane adds nothing
          EXPECT_EQ(bk.q16[a][l], 0);
          EXPECT_EQ(bk.n16[a][l], 0);
          continue;
        }
        const double q = double(sc.shell.points[3 * i + a]) - sc.shell.center_of_mass[a];
        const double held = double(bk.origin[a]) + double(bk.scale) * bk.q16[a][l];
        EXPECT_LE(std::fabs(held - q), 0.5 * double(bk.scale) + 1e-7 * (1 + std::fabs(q))) << i << " " << a;
        EXPECT_LE(std::fabs(bk.n16[a][l] / 32767.0 - double(sc.shell.normals[3 * i + a])),
                  0.5 / 32767 + 1e-12);
      }
    }
  }
  // The block of equal points: no extent but the float origin's rounding.
  EXPECT_LE(sc.shell.blocks[1].scale, 1e-7f * 0.5f / 32767);
  // What 16 bits cannot hold: the reader refuses such a file; filled in by the caller, attaching refuses it.
  for (int bad = 0; bad < 2; ++bad) {
    PointShellData s = shell.value();
    if (bad == 0) s.normals[5] = {2, 0, 0};
    if (bad == 1) s.points[7] = {3e30f, 0, 0};
    const std::string bytes = encode_pointshell(s);
    vs_pointshell v;
    EXPECT_EQ(vs_pointshell_open(bytes.data(), bytes.size(), 0, &v), VS_ERR_BAD_PAYLOAD) << bad;
    ASSERT_EQ(vs_pointshell_open(sc.shell_bytes.data(), sc.shell_bytes.size(), 0, &v), VS_OK);
    std::vector<float> p(v.points, v.points + 3 * size_t(n)), nn(v.normals, v.normals + 3 * size_t(n));
    if (bad == 0) nn[3 * 5] = 2, nn[3 * 5 + 1] = nn[3 * 5 + 2] = 0;
    if (bad == 1) p[3 * 7] = 3e30f, p[3 * 7 + 1] = p[3 * 7 + 2] = 0;
    v.points = p.data();
    v.normals = nn.data();
    std::vector<unsigned char> m2(vs_pointshell_blocks_size(&v));
    EXPECT_EQ(vs_pointshell_attach_blocks(&v, m2.data(), m2.size()), VS_ERR_INVALID_ARGUMENT) << bad;
    EXPECT_EQ(v.blocks, nullptr);
  }
}

// The SIMD kernel against the double-precision scalar one over many poses of a real scene: float and int16
// voxmaps, both depth modes, a shell whose point count is no multiple of 16. Per point the two agree to float
// rounding, so a contact decision may differ only for a point within rounding of a voxel face or of zero
// depth.
TEST(ContactKernels, SimdAgreesWithScalar) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  if (set_test_kernel(VS_KERNEL_SIMD) != VS_KERNEL_SIMD) GTEST_SKIP() << "no SIMD kernel on this CPU";
  set_test_kernel(VS_KERNEL_AUTO);
  auto mesh = load_mesh(test::mesh_path("fandisk.off"));
  ASSERT_TRUE(mesh.ok());
  VoxelizeOptions vo;
  vo.voxel_size = 0.04;
  vo.method = VS_METHOD_CHAMFER;
  vo.band_out = 3;
  auto vm = voxelize(mesh.value(), vo);
  ASSERT_TRUE(vm.ok());
  PointShellOptions o;
  o.points = 4001;
  auto shell = build_point_shell(test::make_icosphere({0.1, 0, 0}, 0.5, 3), o);
  ASSERT_TRUE(shell.ok());
  ASSERT_NE(shell->points.size() % 16, 0u);
  for (vs_encoding enc : {VS_ENCODING_F32, VS_ENCODING_I16}) {
    Scene sc;
    sc.map_bytes = encode_voxmap(vm.value(), enc);
    sc.shell_bytes = encode_pointshell(shell.value());
    open_scene(sc);
    // The same bytes with the shell's blocks attached, with the voxmap's bricks, and the shell the blocks
    // hold.
    Scene blocks, bricked, held;
    open_like(sc, blocks, true, false);
    ASSERT_NE(blocks.shell.blocks, nullptr);
    open_like(sc, bricked, false, true);
    ASSERT_NE(bricked.map.bricks, nullptr);
    held.map_bytes = sc.map_bytes;
    held.shell_bytes = encode_pointshell(as_blocks_hold(shell.value(), blocks.shell));
    open_scene(held);
    // An f32 voxmap with int16 bricks (vs_voxmap_attach_bricks_as), and the i16 file of the same voxmap with
    // its own bricks: the same codes, so the same sums.
    Scene rounded, i16_file;
    std::vector<unsigned char> rounded_bricks;
    if (enc == VS_ENCODING_F32) {
      open_like(sc, rounded, false, false);
      rounded_bricks.resize(vs_voxmap_bricks_size_as(&rounded.map, VS_ENCODING_I16));
      ASSERT_EQ(vs_voxmap_attach_bricks_as(&rounded.map, VS_ENCODING_I16, rounded_bricks.data(),
                                           rounded_bricks.size()),
                VS_OK);
      ASSERT_GT(rounded.map.bricks_error, 0);
      i16_file.map_bytes = encode_voxmap(vm.value(), VS_ENCODING_I16);
      i16_file.shell_bytes = sc.shell_bytes;
      g_attach_bricks = true;
      open_scene(i16_file);
      g_attach_bricks = false;
    }
    uint64_t contacts = 0;
    for (int t = 0; t < 60; ++t) {
      const double s = std::sin(0.7 * t), c = std::cos(0.45 * t);
      const vs_pose pose{{0.4 * c, 0.3 * s, 0.6 * std::sin(0.2 * t)}, {c, 0.3 * s, 0.5, -0.2 * s}};
      for (vs_depth_mode mode : {VS_DEPTH_NEAREST, VS_DEPTH_TRILINEAR}) {
        set_test_kernel(VS_KERNEL_SCALAR);
        const vs_contact_result a = contact(sc, pose, 7, mode);
        set_test_kernel(VS_KERNEL_SIMD);
        const vs_contact_result b = contact(sc, pose, 7, mode);
        set_test_kernel(VS_KERNEL_AUTO);
        // The blocks give the scalar kernel's sums over the shell they hold (their 16-bit rounding of it):
        // the same per-point arithmetic in float.
        set_test_kernel(VS_KERNEL_SCALAR);
        const vs_contact_result held_a = contact(held, pose, 7, mode);
        set_test_kernel(VS_KERNEL_AUTO);
        const vs_contact_result e = contact(blocks, pose, 7, mode);
        // The bricks hold the same values (int16 ones as float): the same sums as the file's layout.
        const vs_contact_result g = contact(bricked, pose, 7, mode);
        EXPECT_LE(std::abs(int(b.contacts) - int(g.contacts)), 1) << t;
        for (int i = 0; i < 3; ++i)
          EXPECT_NEAR(b.force[i], g.force[i], 1e-5 * (7 * a.max_depth * double(a.contacts) + 1e-6));
        EXPECT_LE(std::abs(int(held_a.contacts) - int(e.contacts)), 1) << t;
        for (int i = 0; i < 3; ++i) {
          const double hs = 7 * held_a.max_depth * double(held_a.contacts) + 1e-6;
          EXPECT_NEAR(held_a.force[i], e.force[i], 1e-5 * hs) << t;
          EXPECT_NEAR(held_a.torque[i], e.torque[i], 1.5e-5 * hs) << t;
        }
        contacts += a.contacts;
        EXPECT_LE(std::abs(int(a.contacts) - int(b.contacts)), 1) << t;
        EXPECT_LE(std::abs(int(a.evaluated) - int(b.evaluated)), 1) << t;
        // A point that flips adds at most k * (rounding-sized depth); otherwise float sums of the same terms.
        const double fs = 7 * a.max_depth * double(a.contacts) + 1e-6;
        for (int i = 0; i < 3; ++i) {
          EXPECT_NEAR(a.force[i], b.force[i], 1e-5 * fs) << t << " " << i;
          EXPECT_NEAR(a.torque[i], b.torque[i], 1e-5 * fs * 1.5) << t << " " << i;
        }
        EXPECT_NEAR(a.max_depth, b.max_depth, 1e-5 * vo.voxel_size);
        if (enc == VS_ENCODING_F32) {
          const vs_contact_result r = contact(rounded, pose, 7, mode), f = contact(i16_file, pose, 7, mode);
          EXPECT_LE(std::abs(int(r.contacts) - int(f.contacts)), 1) << t;
          EXPECT_LE(std::abs(int(r.evaluated) - int(a.evaluated)), 1)
              << t;  // the file's floats' far exterior
          // Against the file's floats: each depth within the bricks' rounding (trilinear: a weighted mean).
          const double err = rounded.map.bricks_error;
          EXPECT_NEAR(r.max_depth, a.max_depth, err + 1e-5 * vo.voxel_size) << t;
          for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(r.force[i], f.force[i], 1e-5 * fs) << t << " " << i;
            EXPECT_NEAR(r.torque[i], f.torque[i], 1.5e-5 * fs) << t << " " << i;
            EXPECT_NEAR(r.force[i], a.force[i], 7 * err * double(a.contacts) + 1e-5 * fs) << t << " " << i;
          }
        }
      }
    }
    EXPECT_GT(contacts, 20000u);  // the poses do press the shell in
  }
}

// vs_pose_apply / vs_pose_rotate: a quarter turn about z takes x to y; a quaternion of any length is
// normalised; a zero one is refused with the output zeroed.
TEST(Pose, AppliesItsRotationAndTranslation) {
  const double c = std::sqrt(0.5);
  const vs_pose quarter{{1, 2, 3}, {5 * c, 0, 0, 5 * c}};  // length 5
  const double x[3] = {1, 0, 0};
  double out[3];
  ASSERT_EQ(vs_pose_rotate(&quarter, x, out), VS_OK);
  EXPECT_NEAR(out[0], 0, 1e-15);
  EXPECT_NEAR(out[1], 1, 1e-15);
  EXPECT_NEAR(out[2], 0, 1e-15);
  ASSERT_EQ(vs_pose_apply(&quarter, x, out), VS_OK);
  EXPECT_NEAR(out[0], 1, 1e-15);
  EXPECT_NEAR(out[1], 3, 1e-15);
  EXPECT_NEAR(out[2], 3, 1e-15);
  const vs_pose zero{{1, 2, 3}, {0, 0, 0, 0}};
  EXPECT_EQ(vs_pose_apply(&zero, x, out), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(out[0] == 0 && out[1] == 0 && out[2] == 0, true);
  EXPECT_EQ(vs_pose_rotate(nullptr, x, out), VS_ERR_INVALID_ARGUMENT);
}

}  // namespace voxshell

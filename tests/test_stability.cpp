// The numerical extremes (the stability suite of issue 5), each a case with a stated expectation, measured
// and checked. The offline cases compare exact voxmaps of boxes with the box's closed-form signed distance
// (so a case fails on any error above float storage, not only on NaN); the runtime cases drive the haptic
// tick (vs_sim) with a cube on a table. Each case prints what it measured ("[stability] case: ..."), the
// figures benchmarks/RESULTS.md quotes. The largest grid that fits in memory is built only when asked for
// (--gtest_also_run_disabled_tests: minutes, most of the machine's memory).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <functional>
#include <string>

#include "core/proc_stats.h"
#include "core/stage_timer.h"
#include "tests/test_scenes.h"
#include "tests/test_util.h"
#include "voxshell/voxshell.hpp"

namespace voxshell {
namespace {

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

// Prints and records what a case measured.
void measured(const std::string& what) {
  std::printf("[stability] %s: %s\n", ::testing::UnitTest::GetInstance()->current_test_info()->name(),
              what.c_str());
  ::testing::Test::RecordProperty("measured", what);
}

const Vec3 kLo{0, 0, 0}, kHi{1, 1, 1};

// Error of a voxmap against the box [lo, hi]: the largest |stored - closed form| over every voxel, in voxels
// (the closed form clamped to -band_out outside, as stored), and the voxels on the wrong side.
struct BoxError {
  double max_voxels = 0;
  size_t wrong_side = 0, interior = 0;
  bool finite = true;
};
BoxError box_error(const VoxmapData& m, Vec3 lo, Vec3 hi) {
  BoxError e;
  const double h = m.voxel_size;
  for (uint32_t k = 0; k < m.dims[2]; ++k)
    for (uint32_t j = 0; j < m.dims[1]; ++j)
      for (uint32_t i = 0; i < m.dims[0]; ++i) {
        const size_t v = i + size_t(m.dims[0]) * (j + size_t(m.dims[1]) * k);
        const Vec3 c = m.origin + Vec3{(i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h};
        const double want = std::max(test::box_signed_distance(c, lo, hi), -m.band_out * h);
        const double got = m.values[v];
        if (!std::isfinite(got)) e.finite = false;
        e.max_voxels = std::max(e.max_voxels, std::fabs(got - want) / h);
        if (std::fabs(want) > 1e-6 * h && (got > 0) != (want > 0)) ++e.wrong_side;
        e.interior += m.classes[v] == VS_VOXEL_INTERIOR;
      }
  return e;
}

// Float storage: values are float32 in mesh units, depths up to ~20 voxels: 20 * 2^-24 relative, with room.
constexpr double kExactTol = 1e-5;

// The exact voxmap of `mesh` (resolution 32 unless opt says otherwise) equals the box's closed form within
// float storage at every voxel, with no voxel on the wrong side. Returns the voxmap and its report.
VoxmapData expect_exact_box(const TriangleMesh& mesh, Vec3 lo, Vec3 hi, VoxelizeReport* rep = nullptr,
                            VoxelizeOptions opt = {}) {
  if (opt.resolution == 0 && opt.voxel_size == 0) opt.resolution = 32;
  auto m = voxelize(mesh, opt, rep);
  EXPECT_TRUE(m.ok()) << m.status().message();
  if (!m.ok()) return {};
  const BoxError e = box_error(m.value(), lo, hi);
  EXPECT_TRUE(e.finite);
  EXPECT_LE(e.max_voxels, kExactTol);
  EXPECT_EQ(e.wrong_side, 0u);
  measured(fmt("max error %.2e voxel, %zu wrong side, %ux%ux%u grid", e.max_voxels, e.wrong_side, m->dims[0],
               m->dims[1], m->dims[2]));
  return std::move(m).value();
}

TriangleMesh transformed(TriangleMesh m, double scale, Vec3 offset) {
  for (auto& p : m.vertices) p = p * scale + offset;
  return m;
}

TEST(StabilityVoxmap, UnitCubeReference) {
  expect_exact_box(test::make_box(kLo, kHi), kLo, kHi);
}

TEST(StabilityVoxmap, TranslatedBy1e6) {
  const Vec3 off{1e6 + 0.123456789, -1e6 - 0.987654321, 1e6 + 0.5};
  expect_exact_box(transformed(test::make_box(kLo, kHi), 1, off), kLo + off, kHi + off);
}

TEST(StabilityVoxmap, ScaledTo1eMinus4And1e4) {
  for (double s : {1e-4, 1e4})
    expect_exact_box(transformed(test::make_box(kLo, kHi), s, {0, 0, 0}), kLo * s, kHi * s);
}

// Every triangle split around a point 1e-8 of its edges from its first corner: two slivers of aspect ratio
// 1e8 and a normal triangle, no T-junction (the old edges stay whole).
TEST(StabilityVoxmap, SliverTriangles) {
  const TriangleMesh cube = test::make_box(kLo, kHi);
  TriangleMesh m;
  m.vertices = cube.vertices;
  double aspect = 0;
  for (const auto& t : cube.triangles) {
    const Vec3 a = cube.vertices[t[0]], b = cube.vertices[t[1]], c = cube.vertices[t[2]];
    const uint32_t p = uint32_t(m.vertices.size());
    m.vertices.push_back(a + (b - a) * 1e-8 + (c - a) * 1e-8);
    const std::array<uint32_t, 3> parts[3] = {{t[0], t[1], p}, {t[1], t[2], p}, {t[2], t[0], p}};
    for (const auto& q : parts) {
      m.triangles.push_back(q);
      const Vec3 x = m.vertices[q[0]], y = m.vertices[q[1]], z = m.vertices[q[2]];
      const double longest = std::max({norm(y - x), norm(z - y), norm(x - z)});
      const double area2 = norm(cross(y - x, z - x));
      if (area2 > 0) aspect = std::max(aspect, longest * longest / area2);  // longest edge / height
    }
  }
  EXPECT_GE(aspect, 1e8 * 0.99);
  expect_exact_box(m, kLo, kHi);
}

TEST(StabilityVoxmap, ZeroAreaAndDuplicateFaces) {
  const TriangleMesh cube = test::make_box(kLo, kHi);
  TriangleMesh junk = cube;
  for (size_t t = 0; t < 12; ++t) junk.triangles.push_back(cube.triangles[t]);  // every face twice
  junk.vertices.push_back((cube.vertices[0] + cube.vertices[1]) * 0.5);
  junk.triangles.push_back({0, 0, 1});                                   // two corners the same
  junk.triangles.push_back({0, uint32_t(junk.vertices.size() - 1), 1});  // three collinear corners
  junk.triangles.push_back({3, 3, 3});                                   // a point
  expect_exact_box(junk, kLo, kHi);
}

TEST(StabilityVoxmap, InconsistentOrientation) {
  TriangleMesh flipped = test::make_box(kLo, kHi);
  for (size_t t = 1; t < flipped.triangles.size(); t += 2)
    std::swap(flipped.triangles[t][1], flipped.triangles[t][2]);
  VoxelizeReport rep;
  expect_exact_box(flipped, kLo, kHi, &rep);
  EXPECT_EQ(rep.reoriented_faces, 6u);
}

// A wall 0.3 voxel thick: every voxel it meets is a surface voxel; none is interior.
TEST(StabilityVoxmap, WallThinnerThanAVoxel) {
  const double h = 1.0 / 32;
  const Vec3 lo{0, 0, 0.5 - 0.15 * h}, hi{1, 1, 0.5 + 0.15 * h};
  VoxelizeReport rep;
  expect_exact_box(test::make_box(lo, hi), lo, hi, &rep);
  EXPECT_EQ(rep.counts[VS_VOXEL_INTERIOR], 0u);
  EXPECT_GT(rep.counts[VS_VOXEL_SURFACE], 0u);
}

// A mesh a tenth of a voxel across still has a surface voxel.
TEST(StabilityVoxmap, MeshATenthOfAVoxelAcross) {
  const Vec3 lo{0.3, 0.3, 0.3}, hi{0.4, 0.4, 0.4};
  VoxelizeOptions tiny;
  tiny.voxel_size = 1.0;
  VoxelizeReport rep;
  expect_exact_box(test::make_box(lo, hi), lo, hi, &rep, tiny);
  EXPECT_GT(rep.counts[VS_VOXEL_SURFACE], 0u);
}

// The cube without its top face: flood mode warns (kFloodFillLeak); winding mode calls interior at least 99 %
// of the closed cube's interior voxels and nothing outside the cube.
TEST(StabilityVoxmap, MeshWithHoles) {
  const TriangleMesh cube = test::make_box(kLo, kHi);
  TriangleMesh open = cube;
  open.triangles.erase(open.triangles.begin() + 2, open.triangles.begin() + 4);  // the z = 1 face
  VoxelizeOptions opt;
  opt.resolution = 32;
  VoxelizeReport flood_rep;
  auto flood = voxelize(open, opt, &flood_rep);
  VoxelizeOptions w = opt;
  w.sign = SignMode::kWinding;
  auto wind = voxelize(open, w);
  auto closed = voxelize(cube, opt);
  ASSERT_TRUE(flood.ok() && wind.ok() && closed.ok());
  EXPECT_NE(find_warning(flood_rep.warnings, WarningCode::kFloodFillLeak), nullptr);
  size_t both = 0, inside = 0, outside = 0;
  for (size_t v = 0; v < closed->count(); ++v) {
    const bool a = closed->classes[v] == VS_VOXEL_INTERIOR, b = wind->classes[v] == VS_VOXEL_INTERIOR;
    inside += a, both += a && b, outside += b && closed->classes[v] == VS_VOXEL_EXTERIOR;
  }
  const double agree = inside ? double(both) / double(inside) : 0;
  EXPECT_GE(agree, 0.99);
  EXPECT_EQ(outside, 0u);
  measured(fmt("winding: %.2f%% of %zu interior voxels, %zu outside", 100 * agree, inside, outside));
}

// The largest resolution whose memory estimate fits in the memory available now.
int largest_fitting_resolution(const VoxelizeOptions& opt, uint64_t limit) {
  auto estimate = [&](int n) {
    const uint64_t side = uint64_t(n) + 2 * uint64_t(std::ceil(opt.band_out) + 2);  // the margins, roughly
    return estimate_memory(side * side * side, 12, VS_METHOD_EXACT, false);
  };
  int a = 32, b = 1 << 16;
  while (b - a > 1) {
    const int mid = (a + b) / 2;
    (estimate(mid) <= limit ? a : b) = mid;
  }
  return a;
}

// Twice the largest resolution that fits is refused, with an error that names the estimate, before anything
// is allocated.
TEST(StabilityVoxmap, GridThatDoesNotFitIsRefusedWithoutAllocating) {
  VoxelizeOptions big;
  const uint64_t limit = uint64_t(double(available_memory()) * 0.9);
  const int fits = largest_fitting_resolution(big, limit);
  big.resolution = 2 * fits;
  const uint64_t before = peak_resident_bytes();
  auto refused = voxelize(test::make_box(kLo, kHi), big);
  const uint64_t grew = peak_resident_bytes() - before;
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), Code::kTooLarge);
  EXPECT_EQ(refused.status().field(), "resolution");
  EXPECT_LT(grew, uint64_t(64) << 20);
  measured(fmt("fits: resolution %d of %.1f GiB usable; resolution %d refused; peak memory grew %.1f MiB",
               fits, double(limit) / (1 << 30), big.resolution, double(grew) / (1 << 20)));
}

// The largest grid that fits (an exact cube), built; its peak memory within the estimate and a sample of 2
// million voxels within 1e-5 voxel (plus float32 rounding) of the closed form. About 20 GiB and minutes on a
// 24 GiB machine: run with --gtest_also_run_disabled_tests (benchmarks/run_accuracy does).
TEST(StabilityVoxmap, DISABLED_LargestGridThatFitsBuilds) {
  VoxelizeOptions fit;
  fit.resolution = largest_fitting_resolution(fit, uint64_t(double(available_memory()) * 0.9));
  const uint64_t before = peak_resident_bytes();
  VoxelizeReport rep;
  const auto t0 = std::chrono::steady_clock::now();
  auto m = voxelize(test::make_box(kLo, kHi), fit, &rep);
  const double secs = seconds_since(t0);
  const uint64_t peak = peak_resident_bytes() - before;
  ASSERT_TRUE(m.ok()) << m.status().message();
  // A sample spread over the whole grid (a stride coprime with the dimensions).
  const VoxmapData& map = m.value();
  const double hv = map.voxel_size;
  const size_t count = map.count(), stride = count / 2000000 | 1;
  double worst = 0;
  size_t wrong = 0, sampled = 0, beyond = 0;
  for (size_t v = 0; v < count; v += stride, ++sampled) {
    const uint32_t i = uint32_t(v % map.dims[0]), j = uint32_t(v / map.dims[0] % map.dims[1]),
                   k = uint32_t(v / map.dims[0] / map.dims[1]);
    const Vec3 c = map.origin + Vec3{(i + 0.5) * hv, (j + 0.5) * hv, (k + 0.5) * hv};
    const double want = std::max(test::box_signed_distance(c, kLo, kHi), -map.band_out * hv);
    const double got = map.values[v];
    // float32 storage: half an ulp of depths up to half the grid.
    const double err = std::isfinite(got) ? std::fabs(got - want) / hv : HUGE_VAL;
    worst = std::max(worst, err);
    beyond += err > kExactTol + std::fabs(want) / hv * 1.2e-7;
    wrong += std::fabs(want) > 1e-6 * hv && (got > 0) != (want > 0);
  }
  EXPECT_EQ(beyond, 0u);
  EXPECT_EQ(wrong, 0u);
  EXPECT_LE(peak, rep.memory_estimate);
  measured(
      fmt("built %ux%ux%u (%.2f G voxels) in %.0f s, peak memory %.1f GiB of the estimated %.1f; %zu sampled "
          "voxels within %.1e voxel, %zu on the wrong side",
          map.dims[0], map.dims[1], map.dims[2], double(count) / 1e9, secs, double(peak) / (1 << 30),
          double(rep.memory_estimate) / (1 << 30), sampled, worst, wrong));
}

// The runtime cases: the table with 5 voxels of stored depth, and the cube.
class StabilityRuntime : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new test::TableScene(kBand); }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }
  void SetUp() override { ASSERT_TRUE(scene_->ok); }
  static constexpr double kBand = 5;
  static test::TableScene* scene_;
};
test::TableScene* StabilityRuntime::scene_ = nullptr;

double norm3(const double v[3]) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}
bool finite3(const double v[3]) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// A sim on the table with the cube's shell frame at `start`, at rest.
rt::Sim table_sim(const test::TableScene& sc, const vs_sim_config& cfg, const vs_pose& start) {
  rt::Sim sim;
  EXPECT_EQ(sim.create(cfg, sc.shell), VS_OK);
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}};
  sim.add_voxmap(sc.map, identity);
  sim.reset(start);
  return sim;
}

// Penetration far beyond the stored band: the depth saturates at band + sqrt(3)/2 voxel (the voxel's plane),
// the same at 2x and 4x the band; forces finite.
TEST_F(StabilityRuntime, PenetrationBeyondTheBandSaturates) {
  const test::TableScene& sc = *scene_;
  double depth[2] = {0, 0}, force[2] = {0, 0};
  const double deep[2] = {2, 4};
  for (int q = 0; q < 2; ++q) {
    // The whole cube that deep (the slab is 10 cm thick: the cube's bottom stays inside it).
    const vs_pose at{{0, 0, -deep[q] * kBand * sc.h - 0.04}, {1, 0, 0, 0}};
    rt::Sim sim = table_sim(sc, test::table_config(), at);
    vs_body_state hand{};
    hand.p[2] = at.p[2] + 0.02;
    hand.q[0] = 1;
    vs_sim_output o{};
    sim.tick(hand, o);
    depth[q] = o.max_depth, force[q] = norm3(o.contact_force);
    EXPECT_TRUE(finite3(o.contact_force) && finite3(o.force) && !o.error);
  }
  const double cap = (kBand + std::sqrt(3.0) / 2) * sc.h;
  EXPECT_GT(depth[0], 0);
  EXPECT_LE(depth[0], cap * (1 + 1e-6));
  EXPECT_NEAR(depth[1], depth[0], 1e-9);
  EXPECT_NEAR(force[1], force[0], 1e-9 * std::max(1.0, force[0]));
  measured(fmt("max depth %.4f / %.4f m (cap %.4f m), contact force %.2f / %.2f N", depth[0], depth[1], cap,
               force[0], force[1]));
}

// The cube pushed onto the table (the handle 1 cm below its resting height) for 3 s: stable means every tick
// finite and within the device's limits, and no energy gained (the cube's fastest in the last second below
// its fastest in the first; it does not fully come to rest: the lecture's coupling damps only along the
// handle's offset and the contact is frictionless and undamped, so a sideways sway stays). A configuration
// that vs_coupling_stable() rejects is refused at creation instead (VS_ERR_UNSTABLE).
void expect_stable_push(const test::TableScene& sc, const vs_sim_config& cfg, const std::string& name) {
  rt::Sim sim;
  const vs_status created = sim.create(cfg, sc.shell);
  if (created != VS_OK) {
    EXPECT_EQ(created, VS_ERR_UNSTABLE) << name;
    measured(name + ": refused: " + vs_status_message(created));
    return;
  }
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}}, start{{0, 0, 0.002}, {1, 0, 0, 0}};
  sim.add_voxmap(sc.map, identity);
  sim.reset(start);
  vs_body_state hand{};
  hand.p[2] = 0.02 - 0.01;
  hand.q[0] = 1;
  vs_sim_output o{};
  const double seconds = 3;
  bool clean = true;
  double max_force = 0, max_depth = 0, first_peak = 0, last_peak = 0;
  const long ticks = std::lround(seconds / cfg.dt);
  for (long k = 0; k < ticks; ++k) {
    if (sim.tick(hand, o) != VS_OK || o.error || !finite3(o.force) || !finite3(o.torque) ||
        norm3(o.force) > cfg.limits.max_force * (1 + 1e-12) ||
        norm3(o.torque) > cfg.limits.max_torque * (1 + 1e-12))
      clean = false;
    max_force = std::max(max_force, norm3(o.force));
    max_depth = std::max(max_depth, o.max_depth);
    const double t = (k + 1) * cfg.dt;
    if (t <= 1) first_peak = std::max(first_peak, norm3(o.object.v));
    if (t > seconds - 1) last_peak = std::max(last_peak, norm3(o.object.v));
  }
  EXPECT_TRUE(clean) << name;
  EXPECT_LT(last_peak, first_peak) << name;
  measured(fmt(
      "%s: %s; largest force %.2f N, deepest %.4f m; fastest %.3f m/s in the first second, %.3f in the last",
      name.c_str(), clean ? "clean" : "NOT CLEAN", max_force, max_depth, first_peak, last_peak));
}

TEST_F(StabilityRuntime, CouplingStiffnessFrom10To2000) {
  for (double k : {10.0, 100.0, 1000.0, 2000.0}) {
    vs_sim_config cfg = test::table_config();
    cfg.limits.max_stiffness = k;  // the default coupling takes the device's stiffness
    expect_stable_push(*scene_, cfg, fmt("coupling stiffness %g N/m", k));
  }
}

TEST_F(StabilityRuntime, ContactStiffnessFrom10To1e6) {
  for (double k : {10.0, 1e3, 2e4, 1e5, 1e6}) {
    vs_sim_config cfg = test::table_config();
    cfg.contact_stiffness = k;
    expect_stable_push(*scene_, cfg, fmt("contact stiffness %g N/m", k));
  }
}

TEST_F(StabilityRuntime, TimeStepFrom01To10Milliseconds) {
  for (double dt : {1e-4, 1e-3, 1e-2}) {
    vs_sim_config cfg = test::table_config();
    cfg.dt = dt;
    expect_stable_push(*scene_, cfg, fmt("time step %g ms", dt * 1e3));
  }
  vs_sim_config cfg = test::table_config();
  cfg.dt = 1e-2;
  cfg.contact_stiffness = 100;
  expect_stable_push(*scene_, cfg, "time step 10 ms, contact stiffness 100 N/m");
}

// The handle turning at 50 turns a second in free space for 5 s: the orientation stays a unit quaternion
// (1e-9), the output finite and within the limits.
TEST_F(StabilityRuntime, HandleSpinningAt50TurnsASecond) {
  const vs_sim_config cfg = test::table_config();
  rt::Sim sim;
  ASSERT_EQ(sim.create(cfg, scene_->shell), VS_OK);
  sim.reset(vs_pose{{0, 0, 0.5}, {1, 0, 0, 0}});
  const double w = 2 * M_PI * 50;
  double worst_q = 0, max_t = 0;
  bool clean = true;
  vs_sim_output o{};
  for (int k = 0; k < 5000; ++k) {
    const double a = w * k * cfg.dt / 2;
    vs_body_state hand{};
    hand.p[2] = 0.52;
    hand.q[0] = std::cos(a), hand.q[3] = std::sin(a);
    hand.w[2] = w;
    if (sim.tick(hand, o) != VS_OK || o.error || !finite3(o.force) || !finite3(o.torque) ||
        norm3(o.torque) > cfg.limits.max_torque * (1 + 1e-12))
      clean = false;
    const double qn = std::sqrt(o.object.q[0] * o.object.q[0] + o.object.q[1] * o.object.q[1] +
                                o.object.q[2] * o.object.q[2] + o.object.q[3] * o.object.q[3]);
    worst_q = std::max(worst_q, std::fabs(qn - 1));
    max_t = std::max(max_t, norm3(o.torque));
  }
  EXPECT_TRUE(clean);
  EXPECT_LE(worst_q, 1e-9);
  measured(fmt("unit-norm error at most %.1e, largest torque %.3f N m (limit %.1f)", worst_q, max_t,
               cfg.limits.max_torque));
}

// Device input 1e6 and 1e300 m away: the output within the limits and finite every tick (or zero with the
// error flag).
TEST_F(StabilityRuntime, HugeDeviceInput) {
  for (double far : {1e6, 1e300}) {
    const vs_sim_config cfg = test::table_config();
    rt::Sim sim = table_sim(*scene_, cfg, vs_pose{{0, 0, 0.002}, {1, 0, 0, 0}});
    vs_body_state hand{};
    hand.q[0] = 1;
    hand.p[0] = far;
    vs_sim_output o{};
    double fmax = 0;
    uint32_t errors = 0;
    for (int k = 0; k < 1000; ++k) {
      sim.tick(hand, o);
      ASSERT_TRUE(finite3(o.force) && finite3(o.torque)) << far;
      ASSERT_LE(norm3(o.force), cfg.limits.max_force * (1 + 1e-12)) << far;
      ASSERT_LE(norm3(o.torque), cfg.limits.max_torque * (1 + 1e-12)) << far;
      ASSERT_TRUE(!o.error || norm3(o.force) == 0) << far;
      fmax = std::max(fmax, norm3(o.force));
      errors += o.error;
    }
    measured(fmt("%g m: largest output %.2f N (limit %.0f), %u ticks in the error state", far, fmax,
                 cfg.limits.max_force, errors));
  }
}

// NaN device input: zero output and the error flag at once, held until reset, clean after.
TEST_F(StabilityRuntime, NanDeviceInput) {
  const vs_pose start{{0, 0, 0.002}, {1, 0, 0, 0}};
  rt::Sim sim = table_sim(*scene_, test::table_config(), start);
  vs_body_state hand{};
  hand.q[0] = 1;
  hand.p[2] = 0.01;
  vs_sim_output o{};
  for (int k = 0; k < 100; ++k) sim.tick(hand, o);
  EXPECT_TRUE(norm3(o.force) > 0 && !o.error) << "pressing before";
  hand.v[1] = NAN;
  EXPECT_NE(sim.tick(hand, o), VS_OK);
  EXPECT_TRUE(o.error && norm3(o.force) == 0) << "zero and the error flag at once";
  hand.v[1] = 0;
  sim.tick(hand, o);
  EXPECT_TRUE(o.error && norm3(o.force) == 0) << "held until reset";
  sim.reset(start);
  sim.tick(hand, o);
  EXPECT_TRUE(!o.error && finite3(o.force)) << "clean after";
}

}  // namespace
}  // namespace voxshell

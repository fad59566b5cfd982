// The haptic tick (runtime/include/voxshell/simulation.h): a cube pushed onto a table comes to rest on it and
// pushes the hand back, within the device's limits; free motion follows the handle; bad input gives zero
// output; and a tick allocates nothing (this test binary counts every allocation).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <thread>

#include "formats/pointshell_file.h"
#include "formats/voxmap_file.h"
#include "pointshell/point_shell.h"
#include "test_util.h"
#include "tests/test_scenes.h"
#include "voxelizer/voxelize.h"
#include "voxshell/haptic_loop.h"
#include "voxshell/simulated_hand.hpp"
#include "voxshell/simulation.h"
#include "voxshell/voxshell.hpp"

namespace {
std::atomic<uint64_t> g_allocations{0};
}

// Replacements of the global allocation functions for this test program, every form (plain, nothrow, aligned,
// sized), so that whatever allocates is counted and every pair matches: count, then malloc; free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
void* counted(std::size_t n, std::size_t align = 0) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (n == 0) n = 1;
  if (align > alignof(std::max_align_t)) return std::aligned_alloc(align, (n + align - 1) / align * align);
  return std::malloc(n);
}
}  // namespace
void* operator new(std::size_t n) {
  if (void* p = counted(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return counted(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return counted(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = counted(n, std::size_t(a))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return operator new(n, a);
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted(n, std::size_t(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted(n, std::size_t(a));
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}

namespace voxshell {
namespace {

using Table = test::TableScene;
vs_sim_config config() {
  return test::table_config();
}

double norm3(const double v[3]) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

TEST(Simulation, CubePushedOntoATableRestsOnItAndPushesBack) {
  Table t;
  vs_sim* sim = nullptr;
  const vs_sim_config cfg = config();
  ASSERT_EQ(vs_sim_create(&cfg, &t.shell, &sim), VS_OK);
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}}, start{{0, 0, 0.005}, {1, 0, 0, 0}};
  ASSERT_EQ(vs_sim_add_voxmap(sim, &t.map, &identity), VS_OK);
  ASSERT_EQ(vs_sim_reset(sim, &start), VS_OK);
  // The hand holds the handle 1 cm below the cube's resting height: the cube presses on the table.
  vs_body_state handle{};
  handle.p[2] = 0.02 - 0.01;  // the cube's center of mass would be at z = 0.02 when resting
  handle.q[0] = 1;
  vs_sim_output o{};
  double last[3] = {0, 0, 0};
  const uint64_t before = g_allocations.load();
  for (int k = 0; k < 3000; ++k) {
    ASSERT_EQ(vs_sim_tick(sim, &handle, &o), VS_OK);
    ASSERT_EQ(o.error, 0u);
    ASSERT_LE(norm3(o.force), cfg.limits.max_force * (1 + 1e-12));
    ASSERT_LE(norm3(o.torque), cfg.limits.max_torque * (1 + 1e-12));
    const double df[3] = {o.force[0] - last[0], o.force[1] - last[1], o.force[2] - last[2]};
    ASSERT_LE(norm3(df), cfg.limits.max_force_rate * cfg.dt * (1 + 1e-9));  // no spike, ever
    for (int a = 0; a < 3; ++a) last[a] = o.force[a];
  }
  EXPECT_EQ(g_allocations.load(), before) << "a tick allocated";
  static void* volatile sink;
  sink = ::operator new(8);  // the counter itself works
  ::operator delete(sink);
  EXPECT_EQ(g_allocations.load(), before + 1);
  // At rest on the table where the coupling spring (k_t, pulling 1 cm down) balances the contact: the
  // lecture's (1/N) sum k_v d n over the bottom face's share f of the points is a spring k_v f, so the depth
  // is k_t 0.01 / (k_t + k_v f).
  uint32_t bottom = 0;
  for (uint32_t i = 0; i < t.shell.point_count; ++i) bottom += t.shell.normals[3 * i + 2] == 1.0f;
  const double k_t = vs_sim_coupling(sim).k_t, k_c = cfg.contact_stiffness * bottom / t.shell.point_count;
  const double depth = k_t * 0.01 / (k_t + k_c);
  EXPECT_NEAR(0.02 - o.object.p[2], depth, 0.15 * depth);
  EXPECT_LT(norm3(o.object.v), 0.01);
  EXPECT_GT(o.contacts, bottom / 2);
  // The device pushes the hand up with the coupling's pull, k_t (0.01 - depth) = 12.5 N, limited to 8 N.
  EXPECT_NEAR(o.force[2], std::min(cfg.limits.max_force, k_t * (0.01 - depth)), 0.1);
  EXPECT_LT(std::hypot(o.force[0], o.force[1]), 0.1 * o.force[2]);  // frictionless, nearly symmetric contact
  vs_sim_destroy(sim);
}

TEST(Simulation, FreeMotionFollowsTheHandle) {
  Table t;
  vs_sim* sim = nullptr;
  const vs_sim_config cfg = config();
  ASSERT_EQ(vs_sim_create(&cfg, &t.shell, &sim), VS_OK);  // no voxmap: free space
  const vs_pose start{{0, 0, 0.5}, {1, 0, 0, 0}};
  ASSERT_EQ(vs_sim_reset(sim, &start), VS_OK);
  vs_body_state handle{};
  handle.p[0] = 0.01, handle.p[2] = 0.52;                    // 1 cm to the side of the center of mass
  handle.q[0] = std::cos(0.1), handle.q[3] = std::sin(0.1);  // and turned by 0.2 rad
  vs_sim_output o{};
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(vs_sim_tick(sim, &handle, &o), VS_OK);
  EXPECT_NEAR(o.object.p[0], 0.01, 1e-5);
  EXPECT_NEAR(o.object.p[2], 0.52, 1e-5);
  EXPECT_NEAR(2 * std::atan2(o.object.q[3], o.object.q[0]), 0.2, 1e-4);
  EXPECT_LT(norm3(o.force), 1e-3);
  EXPECT_EQ(o.contacts, 0u);
  vs_sim_destroy(sim);
}

TEST(Simulation, NonFiniteInputZeroesTheOutputUntilReset) {
  Table t;
  vs_sim* sim = nullptr;
  const vs_sim_config cfg = config();
  ASSERT_EQ(vs_sim_create(&cfg, &t.shell, &sim), VS_OK);
  vs_body_state handle{};
  handle.q[0] = 1;
  handle.p[2] = 0.03;
  vs_sim_output o{};
  for (int k = 0; k < 10; ++k) ASSERT_EQ(vs_sim_tick(sim, &handle, &o), VS_OK);
  EXPECT_GT(norm3(o.force), 0);
  handle.v[1] = NAN;
  EXPECT_EQ(vs_sim_tick(sim, &handle, &o), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(o.error, 1u);
  EXPECT_EQ(norm3(o.force), 0);
  handle.v[1] = 0;
  EXPECT_EQ(vs_sim_tick(sim, &handle, &o), VS_OK);  // still in the error state: zero
  EXPECT_EQ(o.error, 1u);
  EXPECT_EQ(norm3(o.force), 0);
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}};
  ASSERT_EQ(vs_sim_reset(sim, &identity), VS_OK);
  EXPECT_EQ(vs_sim_tick(sim, &handle, &o), VS_OK);
  EXPECT_EQ(o.error, 0u);
  vs_sim_destroy(sim);
  // Bad configurations are refused.
  vs_sim_config bad = cfg;
  bad.dt = 0;
  EXPECT_EQ(vs_sim_create(&bad, &t.shell, &sim), VS_ERR_INVALID_ARGUMENT);
  bad = cfg;
  bad.limits.max_force = NAN;
  EXPECT_EQ(vs_sim_create(&bad, &t.shell, &sim), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(sim, nullptr);
}

// A device that holds the handle still and records what it is asked to render.
struct StillHand {
  vs_body_state handle{};
  std::atomic<uint64_t> reads{0}, writes{0};
  std::atomic<double> last_fz{1e9};
  static int read(void* u, vs_body_state* h) {
    auto* self = static_cast<StillHand*>(u);
    *h = self->handle;
    self->reads.fetch_add(1);
    return 0;
  }
  static void write(void* u, const double f[3], const double[3]) {
    auto* self = static_cast<StillHand*>(u);
    self->last_fz.store(f[2]);
    self->writes.fetch_add(1);
  }
};

TEST(HapticLoop, RunsAtItsRateTakesSceneUpdatesAndNeverAllocates) {
  // The scene is built on this thread alone: under ThreadSanitizer (scripts/test's TSan stage), TBB's
  // uninstrumented hand-offs would otherwise read as races; the threads under test are the loop's.
  std::unique_ptr<tbb::global_control> serial =
      std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
  Table t;
  serial.reset();
  vs_sim* sim = nullptr;
  const vs_sim_config cfg = config();
  ASSERT_EQ(vs_sim_create(&cfg, &t.shell, &sim), VS_OK);
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}};
  ASSERT_EQ(vs_sim_add_voxmap(sim, &t.map, &identity), VS_OK);
  const vs_pose start{{0, 0, 0.0005}, {1, 0, 0, 0}};
  ASSERT_EQ(vs_sim_reset(sim, &start), VS_OK);
  StillHand hand;
  hand.handle.q[0] = 1;
  hand.handle.p[2] = 0.015;  // 5 mm below resting: the cube presses on the table
  vs_device device{};
  device.user = &hand;
  device.read = &StillHand::read;
  device.write = &StillHand::write;
  vs_loop* loop = nullptr;
  ASSERT_EQ(vs_loop_create(sim, &device, 1000, &loop), VS_OK);
  ASSERT_EQ(vs_loop_start(loop), VS_OK);
  EXPECT_EQ(vs_loop_start(loop), VS_ERR_INVALID_ARGUMENT);  // already running
  const uint64_t before = g_allocations.load();
  // The application moves the table away and back while the loop runs; it never waits for the loop.
  vs_scene_update update{};
  update.count = 1;
  vs_sim_output latest{};
  uint32_t seen_contact = 0, seen_free = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(400);
  for (int k = 0; std::chrono::steady_clock::now() < end; ++k) {
    update.active[0] = (k / 50) % 2 == 0;  // about 100 ms on, 100 ms off
    update.poses[0] = identity;
    ASSERT_EQ(vs_loop_publish(loop, &update), VS_OK);
    ASSERT_EQ(vs_loop_latest(loop, &latest), VS_OK);
    seen_contact += latest.contacts > 0;
    seen_free += latest.contacts == 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const uint64_t during = g_allocations.load() - before;
  vs_loop_stop(loop);
  const vs_loop_stats st = vs_loop_get_stats(loop);
  EXPECT_EQ(during, 0u) << "the loop or the exchange allocated";
  // About 400 ticks (a loaded machine may run late; the count and the misses say so, the test does not time).
  EXPECT_GT(st.ticks, 100u);
  EXPECT_LT(st.ticks, 500u);
  EXPECT_EQ(hand.reads.load(), st.ticks);
  EXPECT_EQ(hand.writes.load(), st.ticks + 1);  // and a zero wrench at the stop
  EXPECT_EQ(hand.last_fz.load(), 0.0);
  EXPECT_GT(st.updates, 10u);
  EXPECT_GT(seen_contact, 0u);
  EXPECT_GT(seen_free, 0u);
  EXPECT_GT(st.max_period_us, 0);
  EXPECT_EQ(st.read_failures, 0u);
  // Percentiles from the tick-time histogram: ordered, and within the range of the ticks seen.
  EXPECT_GT(st.p50_tick_us, 0);
  EXPECT_LE(st.p50_tick_us, st.p99_tick_us);
  EXPECT_LE(st.p99_tick_us, st.p999_tick_us);
  EXPECT_LE(st.p999_tick_us, st.max_tick_us * (1 + 1e-12));
  vs_loop_destroy(loop);
  vs_sim_destroy(sim);
}

// A device read that stalls 30 ms once (the machine holding the thread off): by default the loop runs the
// ticks that fell due back to back, dropping none; with drop_missed it goes on at the next boundary and
// counts at least the 29 boundaries that passed as dropped. Waits for tick counts, not for time.
struct StallingHand {
  std::atomic<uint64_t> reads{0};
  static int read(void* u, vs_body_state* h) {
    auto* self = static_cast<StallingHand*>(u);
    *h = vs_body_state{};
    h->q[0] = 1;
    h->p[2] = 0.5;  // free space
    if (self->reads.fetch_add(1) == 20) std::this_thread::sleep_for(std::chrono::milliseconds(30));
    return 0;
  }
  static void write(void*, const double[3], const double[3]) {}
};

TEST(HapticLoop, DropsTheTicksAStallPassedOnlyWhenAsked) {
  Table t;
  for (uint32_t drop : {0u, 1u}) {
    vs_sim* sim = nullptr;
    const vs_sim_config cfg = config();
    ASSERT_EQ(vs_sim_create(&cfg, &t.shell, &sim), VS_OK);
    StallingHand hand;
    vs_device device{};
    device.user = &hand;
    device.read = &StallingHand::read;
    device.write = &StallingHand::write;
    vs_loop* loop = nullptr;
    ASSERT_EQ(vs_loop_create(sim, &device, 1000, &loop), VS_OK);
    const vs_loop_options options{0, 200, -1, drop};
    ASSERT_EQ(vs_loop_set_options(loop, &options), VS_OK);
    ASSERT_EQ(vs_loop_start(loop), VS_OK);
    while (vs_loop_get_stats(loop).ticks < 100) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    vs_loop_stop(loop);
    const vs_loop_stats st = vs_loop_get_stats(loop);
    EXPECT_GE(st.misses, 1u) << "drop " << drop;
    // The stalled tick overran its period; without dropping, the ticks that fell due meanwhile run late.
    EXPECT_GE(st.overruns, 1u) << "drop " << drop;
    EXPECT_LE(st.overruns, st.misses);
    if (drop) {
      EXPECT_GE(st.dropped, 29u);
    } else {
      EXPECT_EQ(st.dropped, 0u);
      EXPECT_GE(st.misses, st.overruns + 20) << "the catch-up ticks started late";
    }
    vs_loop_destroy(loop);
    vs_sim_destroy(sim);
  }
}

// Admittance style: the user pushes the handle down with a constant force; the virtual handle, the coupling
// and the cube settle with the cube resting on the table and the contact carrying the user's push (and the
// handle's and cube's weights are not modelled: no gravity). The device is commanded to the handle's state.
TEST(Simulation, AdmittanceHandlePushedOntoTheTableComesToRestBalanced) {
  Table t;
  vs_sim_config cfg = config();
  cfg.handle = {0.2, 1e-3, 20, 0.02};
  cfg.limits.max_force_rate = 0;
  cfg.depth_mode = VS_DEPTH_TRILINEAR;  // continuous contact forces: the pair can come to rest
  vs_sim* sim = nullptr;
  ASSERT_EQ(vs_sim_create(&cfg, &t.shell, &sim), VS_OK);
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}}, start{{0, 0, 0.003}, {1, 0, 0, 0}};
  ASSERT_EQ(vs_sim_add_voxmap(sim, &t.map, &identity), VS_OK);
  ASSERT_EQ(vs_sim_reset(sim, &start), VS_OK);
  const double push[3] = {0, 0, -2}, none[3] = {0, 0, 0};
  vs_sim_output o{};
  const uint64_t before = g_allocations.load();
  for (int k = 0; k < 4000; ++k) {
    ASSERT_EQ(vs_sim_tick_admittance(sim, push, none, &o), VS_OK);
    ASSERT_EQ(o.error, 0u);
  }
  EXPECT_EQ(g_allocations.load(), before);
  // At rest vertically (a frictionless table lets the pair glide sideways under the side points' small
  // asymmetric pushes, against the handle's damping): the handle felt the user's push returned...
  EXPECT_LT(std::fabs(o.handle.v[2]), 1e-4);
  EXPECT_LT(std::fabs(o.object.v[2]), 1e-4);
  EXPECT_LT(norm3(o.object.v), 0.05);
  EXPECT_NEAR(o.force[2], 2, 0.02);
  // ... and the contact on the cube carries it (within the coupling's stretch: the cube sits on the table).
  EXPECT_NEAR(o.contact_force[2], 2, 0.02);
  EXPECT_GT(o.contacts, 0u);
  EXPECT_NEAR(o.object.p[2], 0.02, 0.002);
  // A non-finite user force: zero output and the error state, until reset.
  const double bad[3] = {NAN, 0, 0};
  EXPECT_NE(vs_sim_tick_admittance(sim, bad, none, &o), VS_OK);
  EXPECT_EQ(o.error, 1u);
  EXPECT_EQ(norm3(o.force), 0);
  ASSERT_EQ(vs_sim_tick_admittance(sim, push, none, &o), VS_OK);
  EXPECT_EQ(o.error, 1u);
  // Without config.handle (or with damping too strong for the step) there is no admittance tick.
  vs_sim_config plain = config();
  vs_sim* s2 = nullptr;
  ASSERT_EQ(vs_sim_create(&plain, &t.shell, &s2), VS_OK);
  EXPECT_EQ(vs_sim_tick_admittance(s2, push, none, &o), VS_ERR_INVALID_ARGUMENT);
  vs_sim_destroy(s2);
  plain.handle = {0.2, 1e-3, 500, 0};  // 500 * 1e-3 > 2 * 0.2: refused when the sim is made
  EXPECT_EQ(vs_sim_create(&plain, &t.shell, &s2), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(s2, nullptr);
  vs_sim_destroy(sim);
}

// The workspace: a sphere the handle cannot leave. An admittance handle pushed outwards in free space stops
// on its surface; an impedance handle reported outside is held to it (and the tick says so).
TEST(Simulation, TheHandleStaysInTheWorkspace) {
  Table t;
  vs_sim_config cfg = config();
  cfg.handle = {0.2, 1e-3, 20, 0.02};
  cfg.limits.workspace_radius = 0.1;
  cfg.limits.workspace_center[2] = 0.5;  // far above the table: free space
  vs_sim* sim = nullptr;
  ASSERT_EQ(vs_sim_create(&cfg, &t.shell, &sim), VS_OK);
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}},
      start{{0, 0, 0.48}, {1, 0, 0, 0}};  // center of mass at 0.5
  ASSERT_EQ(vs_sim_add_voxmap(sim, &t.map, &identity), VS_OK);
  ASSERT_EQ(vs_sim_reset(sim, &start), VS_OK);
  const double push[3] = {1, 0, 0}, none[3] = {0, 0, 0};
  vs_sim_output o{};
  double farthest = 0;
  for (int k = 0; k < 3000; ++k) {
    ASSERT_EQ(vs_sim_tick_admittance(sim, push, none, &o), VS_OK);
    const double d[3] = {o.handle.p[0], o.handle.p[1], o.handle.p[2] - 0.5};
    farthest = std::max(farthest, norm3(d));
  }
  EXPECT_LE(farthest, 0.1 * (1 + 1e-12));
  EXPECT_NEAR(o.handle.p[0], 0.1, 1e-6);  // resting against the boundary
  EXPECT_EQ(o.clamped, 1u);
  // Impedance: a handle reported 0.3 from the center is used at 0.1.
  vs_body_state h{};
  h.q[0] = 1;
  h.p[0] = 0.3, h.p[2] = 0.5;
  ASSERT_EQ(vs_sim_tick(sim, &h, &o), VS_OK);
  EXPECT_NEAR(o.handle.p[0], 0.1, 1e-12);
  EXPECT_EQ(o.clamped, 1u);
  vs_sim_destroy(sim);
}

// The loop drives an admittance device: it reads the user's wrench and writes the handle's state every tick.
struct PushingUser {
  std::atomic<uint64_t> reads{0}, writes{0};
  std::atomic<double> last_z{0};
  static int read_wrench(void* u, double f[3], double m[3]) {
    auto* self = static_cast<PushingUser*>(u);
    self->reads.fetch_add(1);
    f[0] = 0, f[1] = 0, f[2] = -1;
    m[0] = m[1] = m[2] = 0;
    return 0;
  }
  static void write_pose(void* u, const vs_body_state* h) {
    auto* self = static_cast<PushingUser*>(u);
    self->writes.fetch_add(1);
    self->last_z.store(h->p[2]);
  }
};

TEST(HapticLoop, DrivesAnAdmittanceDevice) {
  std::unique_ptr<tbb::global_control> serial =
      std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
  Table t;
  serial.reset();
  vs_sim_config cfg = config();
  cfg.handle = {0.2, 1e-3, 20, 0.02};
  vs_sim* sim = nullptr;
  ASSERT_EQ(vs_sim_create(&cfg, &t.shell, &sim), VS_OK);
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}}, start{{0, 0, 0.01}, {1, 0, 0, 0}};
  ASSERT_EQ(vs_sim_add_voxmap(sim, &t.map, &identity), VS_OK);
  ASSERT_EQ(vs_sim_reset(sim, &start), VS_OK);
  PushingUser user;
  vs_device device{};
  device.user = &user;
  device.style = VS_DEVICE_ADMITTANCE;
  device.read_wrench = &PushingUser::read_wrench;
  device.write_pose = &PushingUser::write_pose;
  vs_loop* loop = nullptr;
  ASSERT_EQ(vs_loop_create(sim, &device, 1000, &loop), VS_OK);
  device.write_pose = nullptr;
  vs_loop* bad = nullptr;
  EXPECT_EQ(vs_loop_create(sim, &device, 1000, &bad), VS_ERR_INVALID_ARGUMENT);  // a callback is missing
  ASSERT_EQ(vs_loop_start(loop), VS_OK);
  // Until 100 ticks have run, however slow the machine (a sanitizer build, a loaded host).
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (vs_loop_get_stats(loop).ticks < 100 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  vs_loop_stop(loop);
  const vs_loop_stats st = vs_loop_get_stats(loop);
  EXPECT_GE(st.ticks, 100u);
  EXPECT_EQ(user.reads.load(), st.ticks);
  EXPECT_EQ(user.writes.load(), st.ticks);
  // Pushed down from 1 cm above the table's contact height: the handle went down and stopped above the table.
  const double z = user.last_z.load();
  EXPECT_LT(z, 0.02 + 0.01 - 1e-4);
  EXPECT_GT(z, 0.0);
  vs_loop_destroy(loop);
  vs_sim_destroy(sim);
}

// Contacts shared among threads give the tick of one thread (to float rounding of the sums), with no
// allocation per tick; the pool's threads come and go with the sim.
TEST(Simulation, ThreadedContactsEqualOneThread) {
  Table t;
  vs_sim_config one = config(), four = config();
  four.threads = 4;
  vs_sim *a = nullptr, *b = nullptr;
  ASSERT_EQ(vs_sim_create(&one, &t.shell, &a), VS_OK);
  ASSERT_EQ(vs_sim_create(&four, &t.shell, &b), VS_OK);
  const double s = std::sqrt(0.5);
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}}, turned{{0.001, 0, 0}, {s, 0, 0, s}},
      start{{0.003, -0.002, 0.001}, {1, 0, 0, 0}};
  for (vs_sim* sim : {a, b}) {
    ASSERT_EQ(vs_sim_add_voxmap(sim, &t.map, &identity), VS_OK);
    ASSERT_EQ(vs_sim_add_voxmap(sim, &t.map, &turned), VS_OK);  // two voxmaps: both shared out
    ASSERT_EQ(vs_sim_reset(sim, &start), VS_OK);
  }
  vs_body_state handle{};
  handle.q[0] = 1;
  vs_sim_output oa{}, ob{};
  const uint64_t before = g_allocations.load();
  uint64_t contacts = 0;
  for (int k = 0; k < 300; ++k) {
    // Both from the same state each tick: the cube pressed in by up to 3 mm, tilted, and shifted.
    const double c = std::cos(0.05 * k), sn = std::sin(0.05 * k);
    const vs_pose pose{{0.004 * c, 0.004 * sn, -0.003 * (0.5 + 0.5 * sn)},
                       {1, 0.03 * sn, -0.02 * c, 0.1 * sn}};
    ASSERT_EQ(vs_sim_reset(a, &pose), VS_OK);
    ASSERT_EQ(vs_sim_reset(b, &pose), VS_OK);
    handle.p[2] = 0.02 + pose.p[2];
    ASSERT_EQ(vs_sim_tick(a, &handle, &oa), VS_OK);
    ASSERT_EQ(vs_sim_tick(b, &handle, &ob), VS_OK);
    ASSERT_EQ(oa.contacts, ob.contacts) << k;
    contacts += oa.contacts;
    for (int i = 0; i < 3; ++i) {
      // The SIMD kernel sums in float per run of points; other runs round differently (about 1e-5).
      ASSERT_NEAR(oa.contact_force[i], ob.contact_force[i], 1e-4 * (1 + norm3(oa.contact_force))) << k;
      ASSERT_NEAR(oa.contact_torque[i], ob.contact_torque[i], 1e-4 * (1e-3 + norm3(oa.contact_torque))) << k;
    }
  }
  EXPECT_EQ(g_allocations.load(), before) << "a threaded tick allocated";
  EXPECT_GT(contacts, 1000u);
  vs_sim_destroy(a);
  vs_sim_destroy(b);
}

TEST(Simulation, TheCppLayerOwnsAndForwards) {
  Table t;
  rt::Sim sim;
  EXPECT_FALSE(sim);
  ASSERT_EQ(sim.create(config(), t.shell), VS_OK);
  ASSERT_TRUE(sim);
  ASSERT_EQ(sim.add_voxmap(t.map, vs_pose{{0, 0, 0}, {1, 0, 0, 0}}), VS_OK);
  ASSERT_EQ(sim.reset(vs_pose{{0, 0, 0.001}, {1, 0, 0, 0}}), VS_OK);
  vs_body_state handle{};
  handle.q[0] = 1;
  handle.p[2] = 0.015;
  vs_sim_output o{};
  for (int k = 0; k < 200; ++k) ASSERT_EQ(sim.tick(handle, o), VS_OK);
  EXPECT_GT(o.contacts, 0u);
  rt::Sim moved = std::move(sim);
  EXPECT_FALSE(sim);
  EXPECT_TRUE(moved);
  vs_status st;
  const vs_contact_result r =
      rt::contact(t.map, t.shell, vs_pose{{0, 0, -0.001}, {1, 0, 0, 0}}, 100, VS_DEPTH_NEAREST, &st);
  EXPECT_EQ(st, VS_OK);
  EXPECT_GT(r.force[2], 0);
}

// The C++ layer's owning views: a voxmap and a shell opened from bytes that are then gone, their layouts
// attached by the policy (clearance always, bricks only above its size threshold, the shell's blocks), the
// same forces as the C views over the original bytes; a corrupt file refused.
TEST(Simulation, TheCppLayerOwnsItsBytesAndLayouts) {
  Table t;
  rt::Voxmap map;
  rt::PointShell shell;
  {
    const std::string map_copy = t.map_bytes, shell_copy = t.shell_bytes;
    ASSERT_EQ(map.open(map_copy.data(), map_copy.size()), VS_OK);
    ASSERT_EQ(shell.open(shell_copy.data(), shell_copy.size()), VS_OK);
  }
  // The table's float values (200 x 200 x 50 voxels and the margins) are about 10 MB: bricks from 16 MB on
  // leave them plain.
  ASSERT_GT(map.view().voxel_count * 4, size_t(4) << 20);
  ASSERT_LT(map.view().voxel_count * 4, size_t(16) << 20);
  rt::LayoutPolicy above;
  above.bricks_from_bytes = size_t(16) << 20;
  ASSERT_EQ(map.attach_layouts(above), VS_OK);
  ASSERT_EQ(shell.attach_layouts(above), VS_OK);
  EXPECT_NE(map.view().clearance, nullptr);
  EXPECT_EQ(map.view().bricks, nullptr);
  EXPECT_NE(shell.view().blocks, nullptr);
  ASSERT_EQ(map.attach_layouts(), VS_OK);  // the default: from 4 MB
  EXPECT_NE(map.view().bricks, nullptr);
  EXPECT_EQ(map.view().bricks_error, 0);
  rt::Voxmap moved = std::move(map);
  const vs_pose pose{{0, 0, -0.001}, {1, 0, 0, 0}};
  const vs_contact_result a = rt::contact(moved.view(), shell.view(), pose, 100, VS_DEPTH_NEAREST, nullptr,
                                          VS_KERNEL_SCALAR),
                          b = rt::contact(t.map, t.shell, pose, 100, VS_DEPTH_NEAREST, nullptr,
                                          VS_KERNEL_SCALAR);
  EXPECT_GT(a.contacts, 0u);
  EXPECT_EQ(a.contacts, b.contacts);
  EXPECT_EQ(a.force[2], b.force[2]);
  std::string corrupt = t.map_bytes;
  corrupt[corrupt.size() / 2] ^= 1;
  rt::Voxmap bad;
  EXPECT_EQ(bad.open(corrupt.data(), corrupt.size()), VS_ERR_PAYLOAD_CHECKSUM);
}

// The simulated hand (voxshell/simulated_hand.hpp): its grip is a critically damped spring (a step of the
// target is followed without more than a trace of overshoot, and reached), a steady rendered force F is
// balanced where the spring pulls F back (offset F / K), the path is linear between waypoints and held
// outside them, and the device callbacks route each tick without allocating.
TEST(SimulatedHand, FollowsItsPathAndFeelsTheRenderedForce) {
  const double m = 0.1, K = 300, dt = 1e-3;
  vs_body_state start{};
  start.q[0] = 1;
  start.p[0] = 0.5;
  rt::SimulatedHand step(start, {{0, {0.01, 0, 0}}}, m, K, dt);
  double peak = 0;
  const double zero[3] = {0, 0, 0};
  for (int k = 1; k <= 400; ++k) {
    step.rendered(k * dt, zero);
    peak = std::max(peak, step.handle().p[0] - 0.5);
  }
  EXPECT_NEAR(step.handle().p[0] - 0.5, 0.01, 1e-4);  // 400 ms is 22 time constants of sqrt(m / K)
  EXPECT_LT(peak, 0.01 * 1.01);

  rt::SimulatedHand pushed(start, {{0, {0, 0, 0}}}, m, K, dt);
  const double F[3] = {0, 0, 1.5};
  for (int k = 1; k <= 2000; ++k) pushed.rendered(k * dt, F);
  EXPECT_NEAR(pushed.handle().p[2], 1.5 / K, 1e-6);
  double f[3];
  pushed.user_force(2.0, f);
  EXPECT_NEAR(f[2], -1.5, 1e-4);  // the user's hand holds against the device

  rt::SimulatedHand path(start, {{1, {0, 0, 0}}, {2, {0.1, -0.2, 0.3}}}, m, K, dt);
  double x[3];
  path.target(0.5, x);
  EXPECT_EQ(x[0], 0);
  path.target(1.5, x);
  EXPECT_NEAR(x[0], 0.05, 1e-15);
  EXPECT_NEAR(x[1], -0.1, 1e-15);
  EXPECT_NEAR(x[2], 0.15, 1e-15);
  path.target(9, x);
  EXPECT_NEAR(x[2], 0.3, 1e-15);

  rt::SimulatedHand dev_hand(start, {{0, {0, 0.02, 0}}}, m, K, dt);
  const vs_device imp = dev_hand.device(VS_DEVICE_IMPEDANCE), adm = dev_hand.device(VS_DEVICE_ADMITTANCE);
  EXPECT_EQ(imp.user, &dev_hand);
  EXPECT_EQ(adm.style, uint32_t(VS_DEVICE_ADMITTANCE));
  const uint64_t before = g_allocations.load();
  vs_body_state read{};
  EXPECT_EQ(imp.read(imp.user, &read), 0);
  EXPECT_EQ(read.p[0], 0.5);
  imp.write(imp.user, zero, zero);  // one tick: the spring pulls towards +y
  EXPECT_GT(dev_hand.handle().v[1], 0);
  double user[3], torque[3];
  EXPECT_EQ(adm.read_wrench(adm.user, user, torque), 0);
  EXPECT_GT(user[1], 0);
  EXPECT_EQ(torque[0], 0);
  vs_body_state commanded = start;
  commanded.p[1] = 0.02;
  adm.write_pose(adm.user, &commanded);
  EXPECT_EQ(dev_hand.handle().p[1], 0.02);
  EXPECT_EQ(g_allocations.load(), before) << "a device callback allocated";

  // holding(): the handle at the shell's center of mass, carried by the start pose.
  vs_pointshell shell{};
  shell.center_of_mass[0] = 1;
  const double c = std::sqrt(0.5);
  const vs_body_state h = rt::SimulatedHand::holding(vs_pose{{0, 0, 1}, {c, 0, 0, c}}, shell);
  EXPECT_NEAR(h.p[0], 0, 1e-15);
  EXPECT_NEAR(h.p[1], 1, 1e-15);
  EXPECT_NEAR(h.p[2], 1, 1e-15);
}

}  // namespace
}  // namespace voxshell

// Virtual coupling and rigid-body motion (runtime/include/voxshell/dynamics.h): closed forms, the lecture's
// damping rules, critical damping, and energy over a million 1 kHz ticks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "voxshell/dynamics.h"

namespace voxshell {
namespace {

vs_body_state at(double x, double y, double z) {
  vs_body_state s{};
  s.p[0] = x, s.p[1] = y, s.p[2] = z;
  s.q[0] = 1;
  return s;
}

vs_body box_body(double m, double a, double b, double c) {
  vs_body body{};
  body.mass = m;
  body.inertia[0][0] = m * (b * b + c * c) / 12;
  body.inertia[1][1] = m * (a * a + c * c) / 12;
  body.inertia[2][2] = m * (a * a + b * b) / 12;
  return body;
}

TEST(Coupling, SpringAndTheLecturesDampingRules) {
  const vs_coupling c{200, 5, 3, 0.1};
  const vs_body_state handle = at(0.1, 0.2, 0.3);
  vs_body_state obj = at(0.1, 0.2, 0.25);  // d = (0, 0, 0.05)
  double f[3], m[3];
  ASSERT_EQ(vs_coupling_wrench(&c, &handle, &obj, f, m), VS_OK);
  EXPECT_NEAR(f[2], 200 * 0.05, 1e-12);
  EXPECT_EQ(f[0], 0);
  EXPECT_EQ(m[0], 0);
  // Moving towards the handle: damped, by the component along d only.
  obj.v[0] = 0.7, obj.v[2] = 0.4;
  ASSERT_EQ(vs_coupling_wrench(&c, &handle, &obj, f, m), VS_OK);
  EXPECT_NEAR(f[2], 200 * 0.05 - 5 * 0.4, 1e-12);
  EXPECT_NEAR(f[0], 0, 1e-12);
  // Moving away: no damping.
  obj.v[2] = -0.4;
  ASSERT_EQ(vs_coupling_wrench(&c, &handle, &obj, f, m), VS_OK);
  EXPECT_NEAR(f[2], 200 * 0.05, 1e-12);
  // The handle's own velocity counts: relative velocity.
  vs_body_state moving = handle;
  moving.v[2] = -0.9;  // the handle runs away faster: relative velocity points to the handle
  ASSERT_EQ(vs_coupling_wrench(&c, &moving, &obj, f, m), VS_OK);
  EXPECT_NEAR(f[2], 200 * 0.05 - 5 * 0.5, 1e-12);
}

TEST(Coupling, RotationTakesTheShortestWay) {
  const vs_coupling c{0, 0, 3, 0.5};
  for (double angle : {0.3, -1.2, 2.9, 3.5}) {
    vs_body_state handle = at(0, 0, 0), obj = at(0, 0, 0);
    handle.q[0] = std::cos(angle / 2), handle.q[3] = std::sin(angle / 2);
    double f[3], m[3];
    ASSERT_EQ(vs_coupling_wrench(&c, &handle, &obj, f, m), VS_OK);
    const double shortest = std::remainder(angle, 2 * M_PI);
    EXPECT_NEAR(m[2], 3 * shortest, 1e-12) << angle;
    EXPECT_NEAR(m[0], 0, 1e-12);
    // Spinning towards the handle's orientation is damped; away is not.
    obj.w[2] = shortest > 0 ? 2 : -2;
    ASSERT_EQ(vs_coupling_wrench(&c, &handle, &obj, f, m), VS_OK);
    EXPECT_NEAR(m[2], 3 * shortest - 0.5 * obj.w[2], 1e-12);
    obj.w[2] = -obj.w[2];
    ASSERT_EQ(vs_coupling_wrench(&c, &handle, &obj, f, m), VS_OK);
    EXPECT_NEAR(m[2], 3 * shortest, 1e-12);
  }
}

TEST(Dynamics, CriticallyDampedDefaultsSettleWithoutOvershoot) {
  const vs_body body = box_body(0.2, 0.05, 0.1, 0.02);
  vs_coupling c;
  ASSERT_EQ(vs_coupling_defaults(&body, 2000, &c), VS_OK);
  EXPECT_DOUBLE_EQ(c.k_t, 2000);
  EXPECT_NEAR(c.c_t, 2 * std::sqrt(2000 * 0.2), 1e-9);
  const vs_body_state handle = at(0, 0, 0);
  vs_body_state obj = at(0.02, 0, 0);
  obj.q[0] = std::cos(0.2), obj.q[2] = std::sin(0.2);  // 0.4 rad about y, the axis of the smallest moment
  double min_x = 1, min_angle = 1;
  for (int t = 0; t < 2000; ++t) {
    double f[3], m[3];
    ASSERT_EQ(vs_coupling_wrench(&c, &handle, &obj, f, m), VS_OK);
    ASSERT_EQ(vs_body_step(&body, &obj, f, m, 1e-3), VS_OK);
    min_x = std::min(min_x, obj.p[0]);
    min_angle = std::min(min_angle, 2 * std::atan2(obj.q[2], obj.q[0]));
  }
  EXPECT_NEAR(obj.p[0], 0, 1e-6);
  EXPECT_GT(min_x, -0.02 * 0.01);  // overshoot under 1 %
  EXPECT_NEAR(2 * std::atan2(obj.q[2], obj.q[0]), 0, 1e-6);
  EXPECT_GT(min_angle, -0.4 * 0.01);
}

TEST(Dynamics, NoEnergyGainOverAMillionTicks) {
  // An undamped spring at a device's stiffness limit: the symplectic step keeps the energy bounded (no
  // drift); with the lecture's damping, energy only falls.
  const vs_body body = box_body(0.1, 0.04, 0.04, 0.04);
  for (double damping : {0.0, 1.0}) {
    const vs_coupling c{3000, damping * 2 * std::sqrt(3000 * 0.1), 0.3, damping * 0.01};
    const vs_body_state handle = at(0, 0, 0);
    vs_body_state obj = at(0.01, -0.005, 0.002);
    obj.w[1] = 1.0;
    auto energy = [&] {
      double d2 = 0;
      for (int a = 0; a < 3; ++a) d2 += obj.p[a] * obj.p[a];
      return vs_body_kinetic_energy(&body, &obj) + 0.5 * c.k_t * d2;
    };
    const double e0 = energy();
    double early = 0, late = 0, peak = 0;
    const int n = 1000000;
    for (int t = 0; t < n; ++t) {
      double f[3], m[3];
      ASSERT_EQ(vs_coupling_wrench(&c, &handle, &obj, f, m), VS_OK);
      ASSERT_EQ(vs_body_step(&body, &obj, f, m, 1e-3), VS_OK);
      const double e = energy();
      peak = std::max(peak, e);
      if (t < 10000) early += e;
      if (t >= n - 10000) late += e;
    }
    if (damping == 0) {
      EXPECT_LT(late, early * 1.01);  // averaged over 10 s at both ends
      EXPECT_LT(peak, e0 * 1.2);      // the modified energy's oscillation, no growth
    } else {
      EXPECT_LT(late, early);
      EXPECT_LT(peak, e0 * 1.01);
    }
  }
}

// The implicit gyroscopic step is slightly dissipative (about 5 % of |L| over 100 s of tumbling at 4 rad/s
// here) and never adds energy or momentum: safe for a haptic loop.
TEST(Dynamics, FreeRotationNeverGainsEnergyOrMomentum) {
  const vs_body body = box_body(1.0, 0.3, 0.2, 0.1);  // three distinct moments
  vs_body_state s = at(0, 0, 0);
  s.w[0] = 0.5, s.w[1] = 4.0, s.w[2] = 0.2;  // near the intermediate axis: tumbling
  const double zero[3] = {0, 0, 0};
  auto momentum = [&] {
    // L = R J R^T w in the world frame.
    const double w = s.q[0], x = s.q[1], y = s.q[2], z = s.q[3];
    const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    double wb[3], L[3];
    for (int c = 0; c < 3; ++c) wb[c] = R[0][c] * s.w[0] + R[1][c] * s.w[1] + R[2][c] * s.w[2];
    for (int r = 0; r < 3; ++r) L[r] = 0;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) L[r] += R[r][c] * body.inertia[c][c] * wb[c];
    return std::sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
  };
  const double e0 = vs_body_kinetic_energy(&body, &s), l0 = momentum();
  double e_max = e0, l_max = l0;
  for (int t = 0; t < 100000; ++t) {
    ASSERT_EQ(vs_body_step(&body, &s, zero, zero, 1e-3), VS_OK);
    e_max = std::max(e_max, vs_body_kinetic_energy(&body, &s));
    l_max = std::max(l_max, momentum());
  }
  EXPECT_LE(e_max, e0 * (1 + 1e-9));
  EXPECT_LE(l_max, l0 * (1 + 1e-9));
  EXPECT_GT(momentum(), 0.9 * l0);
  EXPECT_NEAR(s.q[0] * s.q[0] + s.q[1] * s.q[1] + s.q[2] * s.q[2] + s.q[3] * s.q[3], 1, 1e-12);
}

TEST(Dynamics, NonFiniteInputLeavesTheStateAndGivesAnError) {
  const vs_body body = box_body(1, 1, 1, 1);
  vs_body_state s = at(1, 2, 3);
  const vs_body_state before = s;
  const double nan_force[3] = {NAN, 0, 0}, zero[3] = {0, 0, 0};
  EXPECT_EQ(vs_body_step(&body, &s, nan_force, zero, 1e-3), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(std::memcmp(&s, &before, sizeof s), 0);
  EXPECT_EQ(vs_body_step(&body, &s, zero, zero, 0), VS_ERR_INVALID_ARGUMENT);
  vs_body bad = body;
  bad.inertia[0][0] = -1;
  EXPECT_EQ(vs_body_step(&bad, &s, zero, zero, 1e-3), VS_ERR_INVALID_ARGUMENT);
  vs_body_state nan_handle = at(NAN, 0, 0);
  double f[3] = {1, 1, 1}, m[3] = {1, 1, 1};
  const vs_coupling c{1, 1, 1, 1};
  EXPECT_EQ(vs_coupling_wrench(&c, &nan_handle, &s, f, m), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(f[0], 0);  // zero output on error
  EXPECT_EQ(m[2], 0);
}

// vs_coupling_stable() states the integrator's own stability bound: a spring-damper stepped with
// vs_body_step() just inside the bound stays bounded, and just outside it grows, for light and heavy damping.
TEST(Dynamics, StabilityBoundMatchesTheIntegrator) {
  const vs_body body = box_body(2, 1, 1, 1);
  const double dt = 1e-3, m = body.mass;
  for (double a : {0.0, 0.5, 1.5}) {  // c dt / m
    const double c = a * m / dt, k_edge = (4 - 2 * a) * m / (dt * dt);
    for (double factor : {0.98, 1.02}) {
      const double k = k_edge * factor;
      const vs_coupling coupling{k, c, 1, 0.001};
      EXPECT_EQ(vs_coupling_stable(&body, &coupling, 0, 0, dt), factor < 1 ? VS_OK : VS_ERR_UNSTABLE)
          << "a " << a << " factor " << factor;
      vs_body_state s = at(0.001, 0, 0);
      double peak = 0;
      for (int i = 0; i < 20000 && peak < 1; ++i) {
        const double f[3] = {-k * s.p[0] - c * s.v[0], 0, 0}, zero[3] = {0, 0, 0};
        ASSERT_EQ(vs_body_step(&body, &s, f, zero, dt), VS_OK);
        peak = std::max(peak, std::fabs(s.p[0]));
      }
      if (factor < 1)
        EXPECT_LT(peak, 0.01) << "a " << a;  // bounded (10x the start at most)
      else
        EXPECT_GE(peak, 1) << "a " << a;  // grew a thousandfold
    }
  }
  // Extra stiffness counts, and rotation is checked against the smallest moment.
  const vs_coupling soft{10, 1, 0.01, 0.001};
  EXPECT_EQ(vs_coupling_stable(&body, &soft, 0, 0, dt), VS_OK);
  EXPECT_EQ(vs_coupling_stable(&body, &soft, 1e7, 0, dt), VS_ERR_UNSTABLE);
  EXPECT_EQ(vs_coupling_stable(&body, &soft, 0, 1e7, dt), VS_ERR_UNSTABLE);
  EXPECT_EQ(vs_coupling_stable(&body, &soft, -1, 0, dt), VS_ERR_INVALID_ARGUMENT);
}

}  // namespace
}  // namespace voxshell

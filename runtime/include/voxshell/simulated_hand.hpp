// voxshell runtime, C++: a simulated user holding a simulated device, to drive a haptic loop without
// hardware (what `voxshell simulate` and the tests run). The hand follows a scripted path: waypoints (t, dx,
// dy, dz), offsets from where it starts, linear between them and held after the last. Its grip is a
// critically damped spring of stiffness K between the hand and the handle.
//
//  - Impedance device (VS_DEVICE_IMPEDANCE): the handle is a mass m; each tick the spring's pull and the
//    force the loop renders accelerate it (explicit Euler at the loop's dt), so contact pushes the hand back
//    as a real device would.
//  - Admittance device (VS_DEVICE_ADMITTANCE): the spring's pull on the commanded handle is the user's force
//    the device measures; the handle goes where the loop commands it.
//
// Units SI (m, kg, N/m, s); world frame. device() gives the vs_device callbacks for vs_loop_create(); the
// callbacks allocate nothing (the path is copied at construction). One hand drives one loop; not
// thread-safe otherwise.
#pragma once
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "voxshell/contact.h"
#include "voxshell/haptic_loop.h"
#include "voxshell/pointshell.h"

namespace voxshell::rt {

struct HandWaypoint {
  double t;     // s, increasing
  double x[3];  // m, offset of the hand's target from its start
};

class SimulatedHand {
 public:
  // handle: the handle's state at t = 0 (the hand starts holding it there: that is the path's origin).
  // mass > 0 (kg), stiffness > 0 (N/m), dt > 0 (s, the loop's period), path non-empty.
  SimulatedHand(const vs_body_state& handle, std::vector<HandWaypoint> path, double mass, double stiffness,
                double dt)
      : path_(std::move(path)),
        mass_(mass),
        stiffness_(stiffness),
        damping_(2 * std::sqrt(stiffness * mass)),
        dt_(dt),
        handle_(handle) {
    for (int i = 0; i < 3; ++i) origin_[i] = handle.p[i];
  }

  // The handle's state at rest holding a shell posed at `start`: its centre of mass, its orientation.
  static vs_body_state holding(const vs_pose& start, const vs_pointshell& shell) {
    vs_body_state h{};
    vs_pose_apply(&start, shell.center_of_mass, h.p);
    const double n = std::sqrt(start.q[0] * start.q[0] + start.q[1] * start.q[1] + start.q[2] * start.q[2] +
                               start.q[3] * start.q[3]);
    for (int i = 0; i < 4; ++i) h.q[i] = n > 0 ? start.q[i] / n : (i == 0 ? 1 : 0);
    return h;
  }

  // The hand's target at time t (the path's offset, interpolated).
  void target(double t, double out[3]) const {
    const HandWaypoint& first = path_.front();
    const HandWaypoint& last = path_.back();
    if (t <= first.t) return copy(first.x, out);
    if (t >= last.t) return copy(last.x, out);
    size_t i = 1;
    while (path_[i].t < t) ++i;
    const double u = (t - path_[i - 1].t) / (path_[i].t - path_[i - 1].t);
    for (int k = 0; k < 3; ++k) out[k] = path_[i - 1].x[k] + u * (path_[i].x[k] - path_[i - 1].x[k]);
  }
  // The spring's pull on the handle at time t: the user's force.
  void user_force(double t, double f[3]) const {
    double goal[3];
    target(t, goal);
    for (int i = 0; i < 3; ++i)
      f[i] = stiffness_ * (origin_[i] + goal[i] - handle_.p[i]) - damping_ * handle_.v[i];
  }
  // Impedance: one step of the handle under the user's force and the rendered one.
  void rendered(double t, const double force[3]) {
    double f[3];
    user_force(t, f);
    for (int i = 0; i < 3; ++i) {
      handle_.v[i] += dt_ * (f[i] + force[i]) / mass_;
      handle_.p[i] += dt_ * handle_.v[i];
    }
  }
  const vs_body_state& handle() const { return handle_; }
  // Admittance: where the device was commanded.
  void set_handle(const vs_body_state& h) { handle_ = h; }

  // The device callbacks, with this hand as their user; each call is one tick (time k dt, k counting from 1).
  vs_device device(vs_device_style style) {
    vs_device d{};
    d.user = this;
    d.style = style;
    d.read = [](void* u, vs_body_state* h) {
      *h = static_cast<SimulatedHand*>(u)->handle_;
      return 0;
    };
    d.write = [](void* u, const double f[3], const double*) {
      SimulatedHand* H = static_cast<SimulatedHand*>(u);
      H->rendered(double(++H->ticks_) * H->dt_, f);
    };
    d.read_wrench = [](void* u, double f[3], double m[3]) {
      SimulatedHand* H = static_cast<SimulatedHand*>(u);
      H->user_force(double(++H->ticks_) * H->dt_, f);
      m[0] = m[1] = m[2] = 0;
      return 0;
    };
    d.write_pose = [](void* u, const vs_body_state* h) { static_cast<SimulatedHand*>(u)->handle_ = *h; };
    return d;
  }

 private:
  static void copy(const double in[3], double out[3]) {
    for (int i = 0; i < 3; ++i) out[i] = in[i];
  }
  std::vector<HandWaypoint> path_;
  double mass_, stiffness_, damping_, dt_;
  double origin_[3];
  vs_body_state handle_;
  uint64_t ticks_ = 0;
};

}  // namespace voxshell::rt

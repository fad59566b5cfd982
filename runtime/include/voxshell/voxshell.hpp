// voxshell runtime, C++: a thin layer over the C headers (voxmap.h, pointshell.h, contact.h, dynamics.h,
// simulation.h). Same contracts (units, frames, threads); ownership by RAII; errors as vs_status, no
// exceptions, so that it can sit in a haptic loop as the C API does.
#pragma once
#include <cstddef>
#include <utility>

#include "voxshell/contact.h"
#include "voxshell/dynamics.h"
#include "voxshell/pointshell.h"
#include "voxshell/simulation.h"
#include "voxshell/voxmap.h"

namespace voxshell::rt {

// Views over caller-owned file bytes (read or memory-mapped); the bytes must outlive the view.
inline vs_status open(const void* data, std::size_t size, vs_voxmap& out,
                      uint32_t flags = VS_VERIFY_PAYLOAD) {
  return vs_voxmap_open(data, size, flags, &out);
}
inline vs_status open(const void* data, std::size_t size, vs_pointshell& out,
                      uint32_t flags = VS_VERIFY_PAYLOAD) {
  return vs_pointshell_open(data, size, flags, &out);
}

inline vs_contact_result contact(const vs_voxmap& map, const vs_pointshell& shell, const vs_pose& pose,
                                 double stiffness, vs_depth_mode mode = VS_DEPTH_NEAREST,
                                 vs_status* status = nullptr) {
  const vs_contact_params params{stiffness, uint32_t(mode), 0, 0};
  vs_contact_result r;
  const vs_status s = vs_contact_pair(&map, &shell, &pose, &params, &r);
  if (status) *status = s;
  return r;
}

// The haptic tick (simulation.h), owned.
class Sim {
 public:
  Sim() = default;
  Sim(const Sim&) = delete;
  Sim& operator=(const Sim&) = delete;
  Sim(Sim&& o) noexcept : sim_(std::exchange(o.sim_, nullptr)) {}
  Sim& operator=(Sim&& o) noexcept {
    std::swap(sim_, o.sim_);
    return *this;
  }
  ~Sim() { vs_sim_destroy(sim_); }

  vs_status create(const vs_sim_config& config, const vs_pointshell& shell) {
    vs_sim_destroy(sim_);
    sim_ = nullptr;
    return vs_sim_create(&config, &shell, &sim_);
  }
  vs_status add_voxmap(const vs_voxmap& map, const vs_pose& pose) {
    return vs_sim_add_voxmap(sim_, &map, &pose);
  }
  vs_status reset(const vs_pose& shell_pose) { return vs_sim_reset(sim_, &shell_pose); }
  vs_status tick(const vs_body_state& handle, vs_sim_output& out) noexcept {
    return vs_sim_tick(sim_, &handle, &out);
  }
  vs_status tick_admittance(const double force[3], const double torque[3], vs_sim_output& out) noexcept {
    return vs_sim_tick_admittance(sim_, force, torque, &out);
  }
  vs_coupling coupling() const { return vs_sim_coupling(sim_); }
  explicit operator bool() const { return sim_ != nullptr; }

 private:
  vs_sim* sim_ = nullptr;
};

}  // namespace voxshell::rt

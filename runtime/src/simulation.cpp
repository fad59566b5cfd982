// One haptic tick: contacts, motion, coupling, safe output (voxshell/simulation.h).
#include "voxshell/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <vector>

#include "quaternion.h"
#include "voxshell/contact_pool.h"

static_assert(VS_SIM_MAX_VOXMAPS <= VS_CONTACT_POOL_MAX_VOXMAPS, "the pool takes every voxmap of a sim");

struct vs_sim {
  vs_sim_config config;
  vs_body body;
  vs_coupling coupling;
  const vs_pointshell* shell;
  const vs_voxmap* maps[VS_SIM_MAX_VOXMAPS];
  vs_pose map_poses[VS_SIM_MAX_VOXMAPS];
  uint32_t map_active[VS_SIM_MAX_VOXMAPS];
  uint32_t map_count;
  vs_body_state state;
  vs_body_state handle;  // admittance style: the virtual handle
  vs_body handle_body;   // and its mass and inertia (config.handle, checked at create)
  bool admittance;       // config.handle was given
  double last_force[3], last_torque[3];
  uint32_t error;
  vs_contact_pool* pool = nullptr;  // config.threads > 1: the shell's subtrees shared out among threads
  uint32_t ticks = 0;  // parity: which way the contact pass visits the shell (VS_CONTACT_REVERSE)
};

namespace {

constexpr auto rotate = voxshell::detail::qrotate;
constexpr auto unit = voxshell::detail::qunit;

bool finite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}
// Scales v down to at most `limit` in length; true if it did.
bool clamp(double v[3], double limit) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(limit > 0) || n <= limit) return false;
  for (int a = 0; a < 3; ++a) v[a] *= limit / n;
  return true;
}

// Brings a handle outside the workspace sphere back to its surface and drops its outward velocity; true if it
// did.
bool hold_in_workspace(const vs_device_limits& lim, vs_body_state& h) {
  if (!(lim.workspace_radius > 0)) return false;
  double d[3], r2 = 0;
  for (int a = 0; a < 3; ++a) d[a] = h.p[a] - lim.workspace_center[a], r2 += d[a] * d[a];
  const double r = std::sqrt(r2);
  if (r <= lim.workspace_radius) return false;
  const double u[3] = {d[0] / r, d[1] / r, d[2] / r};
  const double vout = h.v[0] * u[0] + h.v[1] * u[1] + h.v[2] * u[2];
  for (int a = 0; a < 3; ++a) {
    h.p[a] = lim.workspace_center[a] + u[a] * lim.workspace_radius;
    if (vout > 0) h.v[a] -= vout * u[a];
  }
  return true;
}

// The error state: zero output (and no remembered output for the rate limit) until vs_sim_reset().
vs_status enter_error(vs_sim* sim, vs_sim_output* out) {
  sim->error = 1;
  std::memset(sim->last_force, 0, sizeof sim->last_force);
  std::memset(sim->last_torque, 0, sizeof sim->last_torque);
  out->error = 1;
  out->object = sim->state;
  return VS_ERR_INVALID_ARGUMENT;
}

}  // namespace

extern "C" {

vs_status vs_sim_create(const vs_sim_config* config, const vs_pointshell* shell, vs_sim** out) {
  if (!out) return VS_ERR_INVALID_ARGUMENT;
  *out = nullptr;
  if (!config || !shell || !(config->dt > 0) || !std::isfinite(config->dt) ||
      !(config->contact_stiffness >= 0) || !std::isfinite(config->contact_stiffness) ||
      config->depth_mode > VS_DEPTH_TRILINEAR || config->kernel > VS_KERNEL_SIMD ||
      !finite(&config->limits.max_force, 4) || !(config->limits.max_force > 0) ||
      !(config->limits.max_torque > 0) || !(config->limits.max_stiffness > 0) ||
      config->limits.max_force_rate < 0 || !finite(&config->coupling.k_t, 4))
    return VS_ERR_INVALID_ARGUMENT;
  // An admittance handle, if given, must be a body whose explicit damping is stable at this step.
  const vs_handle_body& hb = config->handle;
  const bool admittance = hb.mass != 0 || hb.inertia != 0 || hb.damping != 0 || hb.angular_damping != 0;
  if (admittance &&
      (!(hb.mass > 0) || !(hb.inertia > 0) || !(hb.damping >= 0) || !(hb.angular_damping >= 0) ||
       !(hb.damping * config->dt < 2 * hb.mass) || !(hb.angular_damping * config->dt < 2 * hb.inertia)))
    return VS_ERR_INVALID_ARGUMENT;
  vs_sim* s = new (std::nothrow) vs_sim();
  if (!s) return VS_ERR_OUT_OF_MEMORY;
  s->config = *config;
  s->shell = shell;
  s->admittance = admittance;
  s->handle_body = vs_body{hb.mass, {{hb.inertia, 0, 0}, {0, hb.inertia, 0}, {0, 0, hb.inertia}}};
  s->body.mass = shell->mass;
  std::memcpy(s->body.inertia, shell->inertia, sizeof s->body.inertia);
  const vs_coupling& c = config->coupling;
  if (c.k_t == 0 && c.c_t == 0 && c.k_r == 0 && c.c_r == 0) {
    // The device's stiffness, but no stiffer than a natural frequency of 1/(2 dt) allows: the default stays
    // well inside the integrator's stable range at any time step.
    const double k = std::min(config->limits.max_stiffness, s->body.mass * 0.25 / (config->dt * config->dt));
    if (vs_coupling_defaults(&s->body, k, &s->coupling) != VS_OK) {
      delete s;
      return VS_ERR_INVALID_ARGUMENT;
    }
  } else {
    s->coupling = c;
  }
  // The contacts at their stiffest must not make the step unstable either: with every point pushing, point i
  // adds at most k_v / N to the translational stiffness and k_v |r_i|^2 / N to the rotational one (r_i from
  // the center of mass), so k_v and k_v mean(|r|^2) bound them.
  double r2 = 0;
  for (uint32_t i = 0; i < shell->point_count; ++i)
    for (int a = 0; a < 3; ++a) {
      const double d = double(shell->points[3 * i + a]) - shell->center_of_mass[a];
      r2 += d * d;
    }
  if (shell->point_count) r2 /= shell->point_count;
  const vs_status stable = vs_coupling_stable(&s->body, &s->coupling, config->contact_stiffness,
                                              config->contact_stiffness * r2, config->dt);
  if (stable != VS_OK) {
    delete s;
    return stable;
  }
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}};
  vs_sim_reset(s, &identity);
  if (config->threads > 1) {
    const vs_status pooled = vs_contact_pool_create(shell, config->threads, &s->pool);
    if (pooled != VS_OK) {
      vs_sim_destroy(s);
      return pooled;
    }
  }
  *out = s;
  return VS_OK;
}

void vs_sim_destroy(vs_sim* sim) {
  if (sim) vs_contact_pool_destroy(sim->pool);
  delete sim;
}

vs_coupling vs_sim_coupling(const vs_sim* sim) {
  return sim ? sim->coupling : vs_coupling{};
}

vs_status vs_sim_add_voxmap(vs_sim* sim, const vs_voxmap* map, const vs_pose* pose) {
  if (!sim || !map || !pose || sim->map_count >= VS_SIM_MAX_VOXMAPS || !finite(pose->p, 3))
    return VS_ERR_INVALID_ARGUMENT;
  vs_pose p = *pose;
  if (!unit(pose->q, p.q)) return VS_ERR_INVALID_ARGUMENT;
  sim->maps[sim->map_count] = map;
  sim->map_poses[sim->map_count] = p;
  sim->map_active[sim->map_count] = 1;
  ++sim->map_count;
  return VS_OK;
}

vs_status vs_sim_set_voxmap(vs_sim* sim, uint32_t index, const vs_pose* pose, uint32_t active) {
  if (!sim || !pose || index >= sim->map_count || !finite(pose->p, 3)) return VS_ERR_INVALID_ARGUMENT;
  vs_pose p = *pose;
  if (!unit(pose->q, p.q)) return VS_ERR_INVALID_ARGUMENT;
  sim->map_poses[index] = p;
  sim->map_active[index] = active != 0;
  return VS_OK;
}

vs_status vs_sim_reset(vs_sim* sim, const vs_pose* shell_pose) {
  if (!sim || !shell_pose || !finite(shell_pose->p, 3)) return VS_ERR_INVALID_ARGUMENT;
  vs_body_state& st = sim->state;
  std::memset(&st, 0, sizeof st);
  if (!unit(shell_pose->q, st.q)) return VS_ERR_INVALID_ARGUMENT;
  double c[3];
  rotate(st.q, sim->shell->center_of_mass, c);
  for (int a = 0; a < 3; ++a) st.p[a] = shell_pose->p[a] + c[a];
  std::memset(sim->last_force, 0, sizeof sim->last_force);
  std::memset(sim->last_torque, 0, sizeof sim->last_torque);
  sim->handle = st;  // an admittance handle starts where the object is, at rest: no coupling force
  sim->error = 0;
  return VS_OK;
}

vs_status vs_sim_tick(vs_sim* sim, const vs_body_state* handle, vs_sim_output* out) {
  if (!sim || !handle || !out) return VS_ERR_INVALID_ARGUMENT;
  std::memset(out, 0, sizeof *out);
  auto fail = [&] { return enter_error(sim, out); };
  if (sim->error) {
    out->error = 1;
    out->object = sim->state;
    return VS_OK;  // zero output until reset
  }
  if (!finite(handle->p, 3) || !finite(handle->q, 4) || !finite(handle->v, 3) || !finite(handle->w, 3))
    return fail();
  vs_body_state& st = sim->state;
  vs_body_state h = *handle;
  const bool outside = hold_in_workspace(sim->config.limits, h);

  // 1. Contacts, shell frame at the object's pose, in every voxmap.
  double shell_t[3], c[3];
  rotate(st.q, sim->shell->center_of_mass, c);
  for (int a = 0; a < 3; ++a) shell_t[a] = st.p[a] - c[a];
  double fc[3] = {0, 0, 0}, mc[3] = {0, 0, 0};
  // Every other tick the shell last to first: a tick starts with what the one before read last, in cache.
  const vs_contact_params params{sim->config.contact_stiffness, sim->config.depth_mode,
                                 sim->config.point_budget,
                                 (sim->ticks++ & 1) ? uint32_t(VS_CONTACT_REVERSE) : 0u, sim->config.kernel};
  vs_pose shell_pose;
  std::memcpy(shell_pose.p, shell_t, sizeof shell_pose.p);
  std::memcpy(shell_pose.q, st.q, sizeof shell_pose.q);
  if (sim->pool && params.point_budget == 0) {
    // Each active voxmap's relative pose; the pool shares the shell's subtrees out (atomics only).
    const vs_voxmap* maps[VS_SIM_MAX_VOXMAPS];
    vs_pose rel[VS_SIM_MAX_VOXMAPS];
    vs_contact_result part[VS_SIM_MAX_VOXMAPS];
    for (uint32_t i = 0; i < sim->map_count; ++i) {
      maps[i] = sim->map_active[i] ? sim->maps[i] : nullptr;
      if (!maps[i]) continue;
      const vs_pose& mp = sim->map_poses[i];  // its q is unit (vs_sim_add_voxmap, vs_sim_set_voxmap)
      voxshell::detail::pose_in_frame(mp.p, mp.q, shell_t, st.q, rel[i].p, rel[i].q);
    }
    if (vs_contact_pool_run(sim->pool, maps, rel, sim->map_count, &params, part) != VS_OK) return fail();
    for (uint32_t i = 0; i < sim->map_count; ++i) {
      if (!maps[i]) continue;
      const vs_contact_result& r = part[i];
      double f[3], m[3];
      rotate(sim->map_poses[i].q, r.force, f);
      rotate(sim->map_poses[i].q, r.torque, m);
      for (int a = 0; a < 3; ++a) fc[a] += f[a], mc[a] += m[a];
      out->contacts += r.contacts;
      if (r.max_depth > out->max_depth) out->max_depth = r.max_depth;
    }
  } else {
    for (uint32_t i = 0; i < sim->map_count; ++i) {
      if (!sim->map_active[i]) continue;
      vs_contact_result r;
      if (vs_contact_posed(sim->maps[i], &sim->map_poses[i], sim->shell, &shell_pose, &params, &r) != VS_OK)
        return fail();
      for (int a = 0; a < 3; ++a) fc[a] += r.force[a], mc[a] += r.torque[a];
      out->contacts += r.contacts;
      out->represented += r.represented;
      if (r.max_depth > out->max_depth) out->max_depth = r.max_depth;
    }
  }
  const double inv_n = 1.0 / double(sim->shell->point_count);
  for (int a = 0; a < 3; ++a) fc[a] *= inv_n, mc[a] *= inv_n;

  // 2, 3. The object moves under coupling and contact.
  double fs[3], ms[3];
  if (vs_coupling_wrench(&sim->coupling, &h, &st, fs, ms) != VS_OK) return fail();
  double f_total[3], m_total[3];
  for (int a = 0; a < 3; ++a) f_total[a] = fs[a] + fc[a], m_total[a] = ms[a] + mc[a];
  vs_body_state next = st;
  if (vs_body_step(&sim->body, &next, f_total, m_total, sim->config.dt) != VS_OK) return fail();

  // 4. The handle feels the coupling's reaction at the new state, limited.
  if (vs_coupling_wrench(&sim->coupling, &h, &next, fs, ms) != VS_OK) return fail();
  double f_dev[3] = {-fs[0], -fs[1], -fs[2]}, m_dev[3] = {-ms[0], -ms[1], -ms[2]};
  if (!finite(f_dev, 3) || !finite(m_dev, 3)) return fail();
  bool limited = clamp(f_dev, sim->config.limits.max_force);
  limited |= clamp(m_dev, sim->config.limits.max_torque);
  if (sim->config.limits.max_force_rate > 0) {
    const double step = sim->config.limits.max_force_rate * sim->config.dt;
    double df[3] = {f_dev[0] - sim->last_force[0], f_dev[1] - sim->last_force[1],
                    f_dev[2] - sim->last_force[2]};
    if (clamp(df, step)) {
      limited = true;
      for (int a = 0; a < 3; ++a) f_dev[a] = sim->last_force[a] + df[a];
    }
    // Torque rate: the same limit relative to the torque range.
    const double tstep = step * sim->config.limits.max_torque / sim->config.limits.max_force;
    double dm[3] = {m_dev[0] - sim->last_torque[0], m_dev[1] - sim->last_torque[1],
                    m_dev[2] - sim->last_torque[2]};
    if (clamp(dm, tstep)) {
      limited = true;
      for (int a = 0; a < 3; ++a) m_dev[a] = sim->last_torque[a] + dm[a];
    }
  }
  st = next;
  for (int a = 0; a < 3; ++a) {
    out->force[a] = sim->last_force[a] = f_dev[a];
    out->torque[a] = sim->last_torque[a] = m_dev[a];
    out->contact_force[a] = fc[a];
    out->contact_torque[a] = mc[a];
  }
  out->clamped = limited || outside;
  out->object = st;
  out->handle = h;
  return VS_OK;
}

vs_status vs_sim_tick_admittance(vs_sim* sim, const double user_force[3], const double user_torque[3],
                                 vs_sim_output* out) {
  if (!sim || !user_force || !user_torque || !out || !sim->admittance) return VS_ERR_INVALID_ARGUMENT;
  if (sim->error) return vs_sim_tick(sim, &sim->handle, out);  // zero output until reset
  std::memset(out, 0, sizeof *out);
  if (!finite(user_force, 3) || !finite(user_torque, 3)) return enter_error(sim, out);
  // The handle feels the user and last tick's reaction (already limited as a device output would be).
  const vs_handle_body& hb = sim->config.handle;
  const vs_body_state& h0 = sim->handle;
  double f[3], m[3];
  for (int a = 0; a < 3; ++a) {
    f[a] = user_force[a] + sim->last_force[a] - hb.damping * h0.v[a];
    m[a] = user_torque[a] + sim->last_torque[a] - hb.angular_damping * h0.w[a];
  }
  vs_body_state next = sim->handle;
  if (vs_body_step(&sim->handle_body, &next, f, m, sim->config.dt) != VS_OK) return enter_error(sim, out);
  const bool held = hold_in_workspace(sim->config.limits, next);
  sim->handle = next;
  const vs_status st = vs_sim_tick(sim, &sim->handle, out);
  if (held) out->clamped = 1;
  return st;
}

}  // extern "C"

// voxshell simulate VOXMAP POINTSHELL (--push DX,DY,DZ | --handle-path FILE) --duration T --rate HZ --csv OUT.csv:
// the whole haptic loop (voxshell/simulation.h) against a simulated device, in simulated time. The device is a
// hand holding the handle: the handle is a mass pulled by a critically damped spring towards the hand's scripted
// target and pushed by the force the loop renders, so contact pushes back on the hand as on a real device.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "cli/common.h"
#include "formats/atomic_file.h"
#include "voxshell/simulation.h"

namespace voxshell::cli {
namespace {

struct Args {
  std::string map, shell, push, path, csv, start = "0 0 0 1 0 0 0";
  double duration = 1, rate = 1000, stiffness = 0, max_force = 10, max_torque = 1, max_stiffness = 2000,
         max_force_rate = 5000, hand_mass = 0.1, hand_stiffness = 300;
  std::string interp = "nearest";
};

struct Waypoint {
  double t, x[3];
};

int run_simulate(const Args& a) {
  std::string map_bytes, shell_bytes;
  vs_voxmap map;
  vs_pointshell shell;
  if (int rc = open_voxmap_and_shell(a.map, a.shell, map_bytes, shell_bytes, map, shell)) return rc;
  vs_pose start;
  {
    std::istringstream in(a.start);
    if (!(in >> start.p[0] >> start.p[1] >> start.p[2] >> start.q[0] >> start.q[1] >> start.q[2] >> start.q[3]))
      return fail("simulate: --start needs seven numbers \"tx ty tz qw qx qy qz\"", 2);
  }
  vs_sim_config cfg{};
  cfg.dt = 1.0 / a.rate;
  cfg.limits = {a.max_force, a.max_torque, a.max_stiffness, a.max_force_rate, 0, {0, 0, 0}};
  // Default contact stiffness: ten times the device's. The lecture's 1/N makes it the stiffness of the whole shell
  // pressed in, and a contact involves a fraction of the points; the coupling filters it for the device.
  cfg.contact_stiffness = a.stiffness > 0 ? a.stiffness : 10 * a.max_stiffness;
  cfg.depth_mode = a.interp == "trilinear" ? VS_DEPTH_TRILINEAR : VS_DEPTH_NEAREST;
  vs_sim* sim = nullptr;
  if (vs_sim_create(&cfg, &shell, &sim) != VS_OK) return fail(a.shell + ": the shell's mass properties or the options are not usable");
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}};
  if (vs_sim_add_voxmap(sim, &map, &identity) != VS_OK || vs_sim_reset(sim, &start) != VS_OK) {
    vs_sim_destroy(sim);
    return fail("simulate: --start is not a finite pose");
  }
  // The hand's target: a ramp by --push over the duration, or waypoints "t x y z" (offsets from the start).
  std::vector<Waypoint> path;
  if (!a.path.empty()) {
    std::ifstream in(a.path);
    if (!in) {
      vs_sim_destroy(sim);
      return fail(a.path + ": cannot read the handle path");
    }
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ls(line);
      Waypoint w;
      if (!(ls >> w.t >> w.x[0] >> w.x[1] >> w.x[2]) || (!path.empty() && !(w.t > path.back().t))) {
        vs_sim_destroy(sim);
        return fail(a.path + ":" + std::to_string(n) + ": expected \"t dx dy dz\" with t increasing");
      }
      path.push_back(w);
    }
    if (path.empty()) {
      vs_sim_destroy(sim);
      return fail(a.path + ": the handle path has no waypoints");
    }
  } else {
    double d[3] = {0, 0, 0};
    if (!a.push.empty()) {
      std::string p = a.push;
      std::replace(p.begin(), p.end(), ',', ' ');
      std::istringstream in(p);
      if (!(in >> d[0] >> d[1] >> d[2])) {
        vs_sim_destroy(sim);
        return fail("simulate: --push needs DX,DY,DZ", 2);
      }
    }
    path = {{0, {0, 0, 0}}, {a.duration, {d[0], d[1], d[2]}}};
  }
  auto target = [&](double t, double out[3]) {
    if (t <= path.front().t) return (void)std::copy(path.front().x, path.front().x + 3, out);
    if (t >= path.back().t) return (void)std::copy(path.back().x, path.back().x + 3, out);
    size_t i = 1;
    while (path[i].t < t) ++i;
    const double u = (t - path[i - 1].t) / (path[i].t - path[i - 1].t);
    for (int k = 0; k < 3; ++k) out[k] = path[i - 1].x[k] + u * (path[i].x[k] - path[i - 1].x[k]);
  };

  vs_sim_output o{};
  // The hand starts holding the object where it is: its centre of mass and orientation.
  vs_body_state handle{};
  {
    const double n = std::sqrt(start.q[0] * start.q[0] + start.q[1] * start.q[1] + start.q[2] * start.q[2] + start.q[3] * start.q[3]);
    const double w = start.q[0] / n, x = start.q[1] / n, y = start.q[2] / n, z = start.q[3] / n;
    const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    for (int r = 0; r < 3; ++r)
      handle.p[r] = start.p[r] + R[r][0] * shell.center_of_mass[0] + R[r][1] * shell.center_of_mass[1] + R[r][2] * shell.center_of_mass[2];
    handle.q[0] = w, handle.q[1] = x, handle.q[2] = y, handle.q[3] = z;
  }
  const double origin[3] = {handle.p[0], handle.p[1], handle.p[2]};
  const double c_hand = 2 * std::sqrt(a.hand_stiffness * a.hand_mass);
  std::string csv = "t,handle_x,handle_y,handle_z,handle_qw,handle_qx,handle_qy,handle_qz,object_x,object_y,object_z,"
                    "object_qw,object_qx,object_qy,object_qz,force_x,force_y,force_z,torque_x,torque_y,torque_z,"
                    "contacts,tick_us\n";
  const long ticks = long(std::llround(a.duration * a.rate));
  double worst_force = 0, tick_sum = 0, tick_max = 0;
  long errors = 0;
  char row[640];
  for (long k = 1; k <= ticks; ++k) {
    const double t = double(k) * cfg.dt;
    const auto t0 = std::chrono::steady_clock::now();
    const vs_status s = vs_sim_tick(sim, &handle, &o);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    tick_sum += us;
    tick_max = std::max(tick_max, us);
    errors += s != VS_OK || o.error;
    worst_force = std::max(worst_force, std::sqrt(o.force[0] * o.force[0] + o.force[1] * o.force[1] + o.force[2] * o.force[2]));
    // The simulated hand: its target pulls the handle, the rendered force pushes it.
    double goal[3] = {0, 0, 0};
    target(t, goal);
    for (int i = 0; i < 3; ++i) {
      const double f = a.hand_stiffness * (origin[i] + goal[i] - handle.p[i]) - c_hand * handle.v[i] + o.force[i];
      handle.v[i] += cfg.dt * f / a.hand_mass;
      handle.p[i] += cfg.dt * handle.v[i];
    }
    std::snprintf(row, sizeof row,
                  "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u,%.2f\n",
                  t, handle.p[0], handle.p[1], handle.p[2], handle.q[0], handle.q[1], handle.q[2], handle.q[3],
                  o.object.p[0], o.object.p[1], o.object.p[2], o.object.q[0], o.object.q[1], o.object.q[2],
                  o.object.q[3], o.force[0], o.force[1], o.force[2], o.torque[0], o.torque[1], o.torque[2], o.contacts, us);
    csv += row;
  }
  vs_sim_destroy(sim);
  if (!a.csv.empty())
    if (Status s = write_file_atomic(a.csv, csv.data(), csv.size()); !s.ok()) return fail(s);
  std::printf("simulated %.3f s at %.0f Hz (%ld ticks): largest force %.4g N (limit %.4g), final contacts %u, "
              "tick %.1f us mean, %.1f us max%s\n",
              a.duration, a.rate, ticks, worst_force, a.max_force, o.contacts, tick_sum / double(std::max(ticks, 1L)),
              tick_max, errors ? ", ERRORS" : "");
  return errors ? 1 : 0;
}

}  // namespace

void add_simulate(CLI::App& app, Runner& run) {
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("simulate", "Run the haptic loop against a simulated hand and device");
  c->add_option("voxmap", a->map, "The static object (.vxm)")->required();
  c->add_option("pointshell", a->shell, "The held object (.vps)")->required();
  auto* push = c->add_option("--push", a->push, "Move the hand by DX,DY,DZ over the duration");
  auto* path = c->add_option("--handle-path", a->path, "Hand targets: lines \"t dx dy dz\" (offsets from the start)");
  push->excludes(path);
  c->add_option("--start", a->start, "The shell's starting pose \"tx ty tz qw qx qy qz\"")->capture_default_str();
  c->add_option("--duration", a->duration, "Seconds of simulated time")->capture_default_str()->check(CLI::Range(1e-3, 3600.0));
  c->add_option("--rate", a->rate, "Ticks per second")->capture_default_str()->check(CLI::Range(10.0, 100000.0));
  c->add_option("--csv", a->csv, "Write every tick: t, handle pose, object pose, force, torque, contacts, tick_us");
  c->add_option("--stiffness", a->stiffness, "Contact stiffness of the whole shell, N/m (default: 10 x --max-stiffness)");
  c->add_option("--interp", a->interp, "Depth: nearest or trilinear")->check(CLI::IsMember({"nearest", "trilinear"}))->capture_default_str();
  c->add_option("--max-force", a->max_force, "Device force limit, N")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--max-torque", a->max_torque, "Device torque limit, N m")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--max-stiffness", a->max_stiffness, "Device stiffness limit, N/m")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--max-force-rate", a->max_force_rate, "Largest change of the output, N/s (0: unlimited)")->capture_default_str()->check(CLI::NonNegativeNumber);
  c->callback([a, &run] { run = [a] { return run_simulate(*a); }; });
}

}  // namespace voxshell::cli

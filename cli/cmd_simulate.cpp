// voxshell simulate VOXMAP POINTSHELL (--push DX,DY,DZ | --handle-path FILE) --duration T --rate HZ --csv
// OUT.csv
// [--device impedance|admittance] [--realtime [--json]]: the whole haptic loop (voxshell/simulation.h)
// against a simulated device. The device is a hand holding the handle. Impedance: the handle is a mass pulled
// by a critically damped spring towards the hand's scripted target and pushed by the force the loop renders,
// so contact pushes back on the hand as on a real device. Admittance: that spring's pull on the commanded
// handle is the user's force the device measures. In simulated time by default (every tick in the CSV); with
// --realtime, on the haptic loop's thread at the rate for that long, reporting deadline misses and tick-time
// percentiles.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "cli/common.h"
#include "formats/atomic_file.h"
#include "voxshell/haptic_loop.h"
#include "voxshell/simulation.h"

namespace voxshell::cli {
namespace {

struct Args {
  std::string map, shell, push, path, csv, start = "0 0 0 1 0 0 0";
  double duration = 1, rate = 1000, stiffness = 0, max_force = 10, max_torque = 1, max_stiffness = 2000,
         max_force_rate = 5000, hand_mass = 0.1, hand_stiffness = 300;
  std::string interp = "nearest", device = "impedance", bricks = "exact";
  double handle_mass = 0.2, handle_damping = 20;
  bool realtime = false, json = false, drop_missed = false;
  int priority = 80, cpu = -1;
  unsigned spin_us = 200;
  unsigned threads = 1;
};

struct Waypoint {
  double t, x[3];
};

int run_simulate(const Args& a) {
  std::string map_bytes, shell_bytes;
  vs_voxmap map;
  vs_pointshell shell;
  if (int rc = open_voxmap_and_shell(a.map, a.shell, map_bytes, shell_bytes, map, shell)) return rc;
  // The kernel's fast layouts, as a driver would attach them: the shell's compact blocks and the voxmap's
  // clearance (the walk skips what is far from it) always, the voxmap's bricks once its values outgrow a
  // core's second-level cache (a few MB).
  std::vector<unsigned char> blocks(vs_pointshell_blocks_size(&shell)), bricks;
  vs_pointshell_attach_blocks(&shell, blocks.data(), blocks.size());
  std::vector<uint8_t> clearance(vs_voxmap_clearance_size(&map));
  vs_voxmap_attach_clearance(&map, clearance.data(), clearance.size());
  // --bricks i16: an f32 voxmap's bricks rounded to int16 codes (fewer cache lines a tick, the rounding
  // reported in the statistics).
  if (map.voxel_count * (map.encoding == VS_ENCODING_I16 ? 2 : 4) > (uint64_t(4) << 20)) {
    const vs_encoding be = a.bricks == "i16" ? VS_ENCODING_I16 : vs_encoding(map.encoding);
    bricks.resize(vs_voxmap_bricks_size_as(&map, be));
    vs_voxmap_attach_bricks_as(&map, be, bricks.data(), bricks.size());  // refuses a grid it cannot index
    if (map.bricks && map.bricks_error > 0)
      std::fprintf(stderr,
                   "simulate: the voxmap's bricks round its values to int16, within %.3g (%.2g of a voxel)\n",
                   map.bricks_error, map.bricks_error / map.voxel_size);
  }
  vs_pose start;
  {
    std::istringstream in(a.start);
    if (!(in >> start.p[0] >> start.p[1] >> start.p[2] >> start.q[0] >> start.q[1] >> start.q[2] >>
          start.q[3]))
      return fail("simulate: --start needs seven numbers \"tx ty tz qw qx qy qz\"", 2);
  }
  vs_sim_config cfg{};
  cfg.dt = 1.0 / a.rate;
  cfg.threads = a.threads;
  if (a.device == "admittance") {
    cfg.handle = {a.handle_mass, a.handle_mass * 1e-3, a.handle_damping, a.handle_damping * 1e-3};
    if (!(a.handle_damping * cfg.dt < 2 * a.handle_mass))
      return fail("simulate: --handle-damping must be below 2 x --handle-mass x --rate for a stable handle",
                  2);
  }
  if (a.cpu >= 0 && unsigned(a.cpu) >= std::max(1u, std::thread::hardware_concurrency()))
    return fail("simulate: --cpu " + std::to_string(a.cpu) + " is not a CPU of this machine (it has " +
                    std::to_string(std::max(1u, std::thread::hardware_concurrency())) + ")",
                2);
  if (a.realtime && !a.csv.empty())
    return fail("simulate: --csv records simulated time; leave it out with --realtime", 2);
  cfg.limits = {a.max_force, a.max_torque, a.max_stiffness, a.max_force_rate, 0, {0, 0, 0}};
  // Default contact stiffness: ten times the device's. The lecture's 1/N makes it the stiffness of the whole
  // shell pressed in, and a contact involves a fraction of the points; the coupling filters it for the
  // device.
  cfg.contact_stiffness = a.stiffness > 0 ? a.stiffness : 10 * a.max_stiffness;
  cfg.depth_mode = a.interp == "trilinear" ? VS_DEPTH_TRILINEAR : VS_DEPTH_NEAREST;
  vs_sim* sim = nullptr;
  if (vs_sim_create(&cfg, &shell, &sim) != VS_OK)
    return fail(a.shell + ": the shell's mass properties or the options are not usable");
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
    const double n = std::sqrt(start.q[0] * start.q[0] + start.q[1] * start.q[1] + start.q[2] * start.q[2] +
                               start.q[3] * start.q[3]);
    const double w = start.q[0] / n, x = start.q[1] / n, y = start.q[2] / n, z = start.q[3] / n;
    const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    for (int r = 0; r < 3; ++r)
      handle.p[r] = start.p[r] + R[r][0] * shell.center_of_mass[0] + R[r][1] * shell.center_of_mass[1] +
                    R[r][2] * shell.center_of_mass[2];
    handle.q[0] = w, handle.q[1] = x, handle.q[2] = y, handle.q[3] = z;
  }
  // The simulated hand. Impedance: the handle is a mass the hand's spring pulls towards the target and the
  // rendered force pushes. Admittance: the hand's spring to the commanded handle is the user's force.
  struct Hand {
    const Args& a;
    double origin[3], c_hand, dt;
    std::function<void(double, double*)> target;
    vs_body_state handle;  // impedance: the physical handle; admittance: the last commanded one
    long k = 0;
    void user_force(double t, double f[3]) const {
      double goal[3] = {0, 0, 0};
      target(t, goal);
      for (int i = 0; i < 3; ++i)
        f[i] = a.hand_stiffness * (origin[i] + goal[i] - handle.p[i]) - c_hand * handle.v[i];
    }
    void rendered(double t, const double force[3]) {
      double f[3];
      user_force(t, f);
      for (int i = 0; i < 3; ++i) {
        handle.v[i] += dt * (f[i] + force[i]) / a.hand_mass;
        handle.p[i] += dt * handle.v[i];
      }
    }
  };
  Hand hand{a,
            {handle.p[0], handle.p[1], handle.p[2]},
            2 * std::sqrt(a.hand_stiffness * a.hand_mass),
            cfg.dt,
            target,
            handle};
  const bool admittance = a.device == "admittance";
  const long ticks = long(std::llround(a.duration * a.rate));
  if (a.realtime) {
    // The loop's own thread at --rate for --duration of wall-clock time, the hand in the device callbacks.
    vs_device dev{};
    dev.user = &hand;
    dev.style = admittance ? VS_DEVICE_ADMITTANCE : VS_DEVICE_IMPEDANCE;
    dev.read = [](void* u, vs_body_state* h) {
      *h = static_cast<Hand*>(u)->handle;
      return 0;
    };
    dev.write = [](void* u, const double f[3], const double*) {
      Hand* H = static_cast<Hand*>(u);
      H->rendered(double(++H->k) * H->dt, f);
    };
    dev.read_wrench = [](void* u, double f[3], double m[3]) {
      Hand* H = static_cast<Hand*>(u);
      H->user_force(double(++H->k) * H->dt, f);
      m[0] = m[1] = m[2] = 0;
      return 0;
    };
    dev.write_pose = [](void* u, const vs_body_state* h) { static_cast<Hand*>(u)->handle = *h; };
    vs_loop* loop = nullptr;
    const vs_loop_options lo{a.priority, a.spin_us, a.cpu, a.drop_missed ? 1u : 0u};
    if (vs_loop_create(sim, &dev, a.rate, &loop) != VS_OK || vs_loop_set_options(loop, &lo) != VS_OK ||
        vs_loop_start(loop) != VS_OK) {
      vs_loop_destroy(loop);
      vs_sim_destroy(sim);
      return fail("simulate: could not start the haptic loop");
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(a.duration));
    vs_loop_stop(loop);
    const vs_loop_stats st = vs_loop_get_stats(loop);
    vs_loop_latest(loop, &o);
    vs_loop_destroy(loop);
    vs_sim_destroy(sim);
    if (a.json) {
      nlohmann::json j{
          {"ticks", st.ticks},
          {"misses", st.misses},
          {"overruns", st.overruns},
          {"dropped", st.dropped},
          {"rate_hz", a.rate},
          {"duration_s", a.duration},
          {"points", shell.point_count},
          {"device", a.device},
          {"tick_us",
           {{"p50", st.p50_tick_us},
            {"p99", st.p99_tick_us},
            {"p999", st.p999_tick_us},
            {"max", st.max_tick_us},
            {"mean", st.mean_tick_us}}},
          {"max_period_us", st.max_period_us},
          {"final_contacts", o.contacts},
          {"error", o.error},
          {"realtime_priority", st.realtime != 0},
          {"spin_us", a.spin_us},
          {"cpu", a.cpu},
          {"bricks", map.bricks ? (map.bricks_encoding == VS_ENCODING_I16 ? "i16" : "f32") : "none"},
          {"bricks_error", map.bricks ? map.bricks_error : 0.0}};
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf(
          "ran %llu ticks at %.0f Hz for %.3f s (%s device, %u points): %llu deadline misses (%llu "
          "overruns), %llu "
          "ticks dropped; "
          "tick p50 %.1f "
          "us, "
          "p99 %.1f us, p99.9 %.1f us, max %.1f us; longest period %.1f us; final contacts %u; %s%s\n",
          (unsigned long long)st.ticks, a.rate, a.duration, a.device.c_str(), shell.point_count,
          (unsigned long long)st.misses, (unsigned long long)st.overruns, (unsigned long long)st.dropped,
          st.p50_tick_us, st.p99_tick_us, st.p999_tick_us, st.max_tick_us, st.max_period_us, o.contacts,
          st.realtime ? "real-time priority" : "time-shared (no real-time priority)",
          o.error ? ", ERROR" : "");
    }
    return o.error ? 1 : 0;
  }
  std::string csv =
      "t,handle_x,handle_y,handle_z,handle_qw,handle_qx,handle_qy,handle_qz,object_x,object_y,object_z,"
      "object_qw,object_qx,object_qy,object_qz,force_x,force_y,force_z,torque_x,torque_y,torque_z,"
      "contacts,tick_us\n";
  double worst_force = 0, tick_sum = 0, tick_max = 0;
  long errors = 0;
  char row[640];
  for (long k = 1; k <= ticks; ++k) {
    const double t = double(k) * cfg.dt;
    const auto t0 = std::chrono::steady_clock::now();
    vs_status s;
    if (admittance) {
      double f[3];
      const double none[3] = {0, 0, 0};
      hand.user_force(t, f);
      s = vs_sim_tick_admittance(sim, f, none, &o);
    } else {
      s = vs_sim_tick(sim, &hand.handle, &o);
    }
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    tick_sum += us;
    tick_max = std::max(tick_max, us);
    errors += s != VS_OK || o.error;
    worst_force = std::max(
        worst_force, std::sqrt(o.force[0] * o.force[0] + o.force[1] * o.force[1] + o.force[2] * o.force[2]));
    if (admittance)
      hand.handle = o.handle;  // the device goes where it is commanded
    else
      hand.rendered(t, o.force);
    const vs_body_state& hs = admittance ? o.handle : hand.handle;
    std::snprintf(row, sizeof row,
                  "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
                  "%.9g,%.9g,%.9g,%u,%.2f\n",
                  t, hs.p[0], hs.p[1], hs.p[2], hs.q[0], hs.q[1], hs.q[2], hs.q[3], o.object.p[0],
                  o.object.p[1], o.object.p[2], o.object.q[0], o.object.q[1], o.object.q[2], o.object.q[3],
                  o.force[0], o.force[1], o.force[2], o.torque[0], o.torque[1], o.torque[2], o.contacts, us);
    csv += row;
  }
  vs_sim_destroy(sim);
  if (!a.csv.empty())
    if (Status s = write_file_atomic(a.csv, csv.data(), csv.size()); !s.ok()) return fail(s);
  std::printf(
      "simulated %.3f s at %.0f Hz (%ld ticks): largest force %.4g N (limit %.4g), final contacts %u, "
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
  auto* path =
      c->add_option("--handle-path", a->path, "Hand targets: lines \"t dx dy dz\" (offsets from the start)");
  push->excludes(path);
  c->add_option("--start", a->start, "The shell's starting pose \"tx ty tz qw qx qy qz\"")
      ->capture_default_str();
  c->add_option("--duration", a->duration, "Seconds of simulated time")
      ->capture_default_str()
      ->check(CLI::Range(1e-3, 3600.0));
  c->add_option("--rate", a->rate, "Ticks per second")
      ->capture_default_str()
      ->check(CLI::Range(10.0, 100000.0));
  c->add_option("--csv", a->csv,
                "Write every tick: t, handle pose, object pose, force, torque, contacts, tick_us");
  c->add_option("--stiffness", a->stiffness,
                "Contact stiffness of the whole shell, N/m (default: 10 x --max-stiffness)");
  c->add_option(
       "--bricks", a->bricks,
       "The kernel's bricks of a voxmap over 4 MB: exact (its own values) or i16 (an f32 voxmap's "
       "values rounded to int16 codes, about 1/32767 of its largest depth: fewer cache lines a tick)")
      ->check(CLI::IsMember({"exact", "i16"}));
  c->add_option("--interp", a->interp, "Depth: nearest or trilinear")
      ->check(CLI::IsMember({"nearest", "trilinear"}))
      ->capture_default_str();
  c->add_option("--max-force", a->max_force, "Device force limit, N")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--max-torque", a->max_torque, "Device torque limit, N m")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--max-stiffness", a->max_stiffness, "Device stiffness limit, N/m")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--max-force-rate", a->max_force_rate, "Largest change of the output, N/s (0: unlimited)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c->add_option(
       "--device", a->device,
       "impedance (the hand moves the handle) or admittance (the hand's force moves a virtual handle)")
      ->capture_default_str()
      ->check(CLI::IsMember({"impedance", "admittance"}));
  c->add_option("--handle-mass", a->handle_mass, "Admittance: the virtual handle's mass, kg")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--handle-damping", a->handle_damping, "Admittance: the virtual handle's damping, N s/m")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c->add_flag("--realtime", a->realtime,
              "Run the haptic loop thread for --duration of wall-clock time; report its tick statistics");
  c->add_flag("--json", a->json, "With --realtime: the statistics as JSON");
  c->add_option("--threads", a->threads,
                "Threads for each tick's contacts (the extra ones spin between ticks)")
      ->capture_default_str()
      ->check(CLI::Range(1u, 64u));
  c->add_flag(
      "--drop-missed", a->drop_missed,
      "With --realtime: after an overrun go on at the next tick boundary instead of running the ticks "
      "that fell due back to back");
  c->add_option("--priority", a->priority,
                "With --realtime: SCHED_FIFO priority of the loop thread (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  c->add_option("--spin-us", a->spin_us,
                "With --realtime: wake this long before each tick and spin to it (a period or more: never "
                "sleep; Linux then takes 50 ms a second from a CPU a real-time thread holds)")
      ->capture_default_str()
      ->check(CLI::Range(0u, 100000u));
  c->add_option("--cpu", a->cpu, "With --realtime: pin the loop thread to this CPU (-1: any)")
      ->capture_default_str()
      ->check(CLI::Range(-1, 1023));
  c->callback([a, &run] { run = [a] { return run_simulate(*a); }; });
}

}  // namespace voxshell::cli

// voxshell simulate VOXMAP POINTSHELL (--push DX,DY,DZ | --handle-path FILE) --duration T --rate HZ
// [--csv OUT.csv] [--device impedance|admittance] [--realtime [--json]]: the whole haptic loop
// (voxshell/simulation.h) against a simulated hand holding a simulated device (voxshell/simulated_hand.hpp).
// In simulated time by default (every tick in the CSV); with --realtime, on the haptic loop's thread at the
// rate for that long, reporting deadline misses and tick-time percentiles.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "cli/common.h"
#include "formats/atomic_file.h"
#include "formats/describe.h"
#include "voxshell/simulated_hand.hpp"
#include "voxshell/voxshell.hpp"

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

// The hand's path: waypoints "t dx dy dz" from --handle-path, or a ramp by --push over the duration.
// Returns 0, or the exit code of the error it printed.
int read_path(const Args& a, std::vector<rt::HandWaypoint>& path) {
  if (a.path.empty()) {
    double d[3] = {0, 0, 0};
    if (!a.push.empty()) {
      std::string p = a.push;
      std::replace(p.begin(), p.end(), ',', ' ');
      std::istringstream in(p);
      std::string extra;
      if (!(in >> d[0] >> d[1] >> d[2]) || (in >> extra) || !std::isfinite(d[0] + d[1] + d[2]))
        return fail("simulate: --push needs three finite numbers DX,DY,DZ, got '" + a.push + "'", 2);
    }
    path = {{0, {0, 0, 0}}, {a.duration, {d[0], d[1], d[2]}}};
    return 0;
  }
  auto text = read_file_bytes(a.path);
  if (!text.ok()) return fail(text.status().message() + " (the handle path)");
  std::istringstream in(text.value());
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    rt::HandWaypoint w;
    std::string extra;
    if (!(ls >> w.t >> w.x[0] >> w.x[1] >> w.x[2]) || (ls >> extra) ||
        !std::isfinite(w.t + w.x[0] + w.x[1] + w.x[2]) || (!path.empty() && !(w.t > path.back().t)))
      return fail(a.path + ":" + std::to_string(n) +
                  ": expected four finite numbers \"t dx dy dz\" with t increasing");
    path.push_back(w);
  }
  return path.empty() ? fail(a.path + ": the handle path has no waypoints") : 0;
}

// The sim's configuration from the options; 0, or the exit code of the error it printed.
int configure(const Args& a, vs_sim_config& cfg) {
  cfg = vs_sim_config{};
  cfg.dt = 1.0 / a.rate;
  cfg.threads = a.threads;
  if (a.device == "admittance") {
    cfg.handle = {a.handle_mass, a.handle_mass * 1e-3, a.handle_damping, a.handle_damping * 1e-3};
    if (!(a.handle_damping * cfg.dt < 2 * a.handle_mass))
      return fail("simulate: --handle-damping must be below 2 x --handle-mass x --rate for a stable handle",
                  2);
  }
  const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
  if (a.cpu >= 0 && unsigned(a.cpu) >= cpus)
    return fail("simulate: --cpu " + std::to_string(a.cpu) + " is not a CPU of this machine (it has " +
                    std::to_string(cpus) + ")",
                2);
  if (a.realtime && !a.csv.empty())
    return fail("simulate: --csv records simulated time; leave it out with --realtime", 2);
  if (!a.csv.empty())
    if (int rc = check_output(a.csv, {a.map, a.shell, a.path}, "--csv")) return rc;
  cfg.limits = {a.max_force, a.max_torque, a.max_stiffness, a.max_force_rate, 0, {0, 0, 0}};
  // Default contact stiffness: ten times the device's. The lecture's 1/N makes it the stiffness of the whole
  // shell pressed in, and a contact involves a fraction of the points; the coupling filters it for the
  // device.
  cfg.contact_stiffness = a.stiffness > 0 ? a.stiffness : 10 * a.max_stiffness;
  cfg.depth_mode = a.interp == "trilinear" ? VS_DEPTH_TRILINEAR : VS_DEPTH_NEAREST;
  return 0;
}

// --realtime: the loop's own thread at --rate for --duration of wall-clock time, the hand in the device
// callbacks.
int run_realtime(const Args& a, rt::Sim& sim, rt::SimulatedHand& hand, const vs_voxmap& map,
                 const vs_pointshell& shell) {
  const vs_device dev = hand.device(a.device == "admittance" ? VS_DEVICE_ADMITTANCE : VS_DEVICE_IMPEDANCE);
  rt::Loop loop;
  const vs_loop_options lo{a.priority, a.spin_us, a.cpu, a.drop_missed ? 1u : 0u};
  if (loop.create(sim, dev, a.rate) != VS_OK || loop.set_options(lo) != VS_OK || loop.start() != VS_OK)
    return fail("simulate: could not start the haptic loop");
  std::this_thread::sleep_for(std::chrono::duration<double>(a.duration));
  loop.stop();
  const vs_loop_stats st = loop.stats();
  vs_sim_output o{};
  loop.latest(o);
  if (a.json) {
    nlohmann::json j = describe_loop_stats(st);
    j.update({{"rate_hz", a.rate},
              {"duration_s", a.duration},
              {"points", shell.point_count},
              {"device", a.device},
              {"final_contacts", o.contacts},
              {"error", o.error},
              {"spin_us", a.spin_us},
              {"cpu", a.cpu},
              {"bricks", map.bricks ? (map.bricks_encoding == VS_ENCODING_I16 ? "i16" : "f32") : "none"},
              {"bricks_error", map.bricks ? map.bricks_error : 0.0}});
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf(
        "ran %llu ticks at %.0f Hz for %.3f s (%s device, %u points): %llu deadline misses (%llu overruns), "
        "%llu ticks dropped; tick p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us; longest period %.1f "
        "us; final contacts %u; %s%s\n",
        (unsigned long long)st.ticks, a.rate, a.duration, a.device.c_str(), shell.point_count,
        (unsigned long long)st.misses, (unsigned long long)st.overruns, (unsigned long long)st.dropped,
        st.p50_tick_us, st.p99_tick_us, st.p999_tick_us, st.max_tick_us, st.max_period_us, o.contacts,
        st.realtime ? "real-time priority" : "time-shared (no real-time priority)", o.error ? ", ERROR" : "");
  }
  return o.error ? 1 : 0;
}

// In simulated time: every tick in turn, each in the CSV.
int run_simulated(const Args& a, rt::Sim& sim, rt::SimulatedHand& hand, double dt) {
  const bool admittance = a.device == "admittance";
  const long ticks = long(std::llround(a.duration * a.rate));
  std::string csv =
      "t,handle_x,handle_y,handle_z,handle_qw,handle_qx,handle_qy,handle_qz,object_x,object_y,object_z,"
      "object_qw,object_qx,object_qy,object_qz,force_x,force_y,force_z,torque_x,torque_y,torque_z,"
      "contacts,tick_us\n";
  double worst_force = 0, tick_sum = 0, tick_max = 0;
  long errors = 0;
  vs_sim_output o{};
  char row[640];
  for (long k = 1; k <= ticks; ++k) {
    const double t = double(k) * dt;
    const auto t0 = std::chrono::steady_clock::now();
    vs_status s;
    if (admittance) {
      double f[3];
      const double none[3] = {0, 0, 0};
      hand.user_force(t, f);
      s = sim.tick_admittance(f, none, o);
    } else {
      s = sim.tick(hand.handle(), o);
    }
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    tick_sum += us;
    tick_max = std::max(tick_max, us);
    errors += s != VS_OK || o.error;
    worst_force = std::max(
        worst_force, std::sqrt(o.force[0] * o.force[0] + o.force[1] * o.force[1] + o.force[2] * o.force[2]));
    if (admittance)
      hand.set_handle(o.handle);  // the device goes where it is commanded
    else
      hand.rendered(t, o.force);
    const vs_body_state& hs = hand.handle();
    std::snprintf(row, sizeof row,
                  "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
                  "%.9g,%.9g,%.9g,%u,%.2f\n",
                  t, hs.p[0], hs.p[1], hs.p[2], hs.q[0], hs.q[1], hs.q[2], hs.q[3], o.object.p[0],
                  o.object.p[1], o.object.p[2], o.object.q[0], o.object.q[1], o.object.q[2], o.object.q[3],
                  o.force[0], o.force[1], o.force[2], o.torque[0], o.torque[1], o.torque[2], o.contacts, us);
    csv += row;
  }
  if (!a.csv.empty())
    if (Status s = write_file_atomic(a.csv, csv.data(), csv.size()); !s.ok()) return fail(s);
  std::printf(
      "simulated %.3f s at %.0f Hz (%ld ticks): largest force %.4g N (limit %.4g), final contacts %u, "
      "tick %.1f us mean, %.1f us max%s\n",
      a.duration, a.rate, ticks, worst_force, a.max_force, o.contacts, tick_sum / double(std::max(ticks, 1L)),
      tick_max, errors ? ", ERRORS" : "");
  return errors ? 1 : 0;
}

int run_simulate(const Args& a) {
  rt::Voxmap map;
  rt::PointShell shell;
  if (int rc = open_voxmap_and_shell(a.map, a.shell, map, shell)) return rc;
  // The kernel's layouts, by the runtime's policy (--bricks i16: an f32 voxmap's bricks rounded to int16).
  rt::LayoutPolicy policy;
  policy.round_bricks_to_i16 = a.bricks == "i16";
  if (map.attach_layouts(policy) != VS_OK || shell.attach_layouts(policy) != VS_OK)
    return fail("simulate: out of memory for the kernel's layouts");
  const vs_voxmap& m = map.view();
  if (m.bricks && m.bricks_error > 0)
    std::fprintf(stderr,
                 "simulate: the voxmap's bricks round its values to int16, within %.3g (%.2g of a voxel)\n",
                 m.bricks_error, m.bricks_error / m.voxel_size);
  vs_pose start;
  if (!parse_pose(a.start, &start))
    return fail(
        "simulate: --start needs seven finite numbers \"tx ty tz qw qx qy qz\" (a non-zero quaternion)", 2);
  vs_sim_config cfg;
  if (int rc = configure(a, cfg)) return rc;
  std::vector<rt::HandWaypoint> path;
  if (int rc = read_path(a, path)) return rc;
  rt::Sim sim;
  if (const vs_status s = sim.create(cfg, shell.view()); s != VS_OK)
    return fail(a.shell + ": the shell's mass properties or the options are not usable (" +
                vs_status_message(s) + ")");
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}};
  if (sim.add_voxmap(m, identity) != VS_OK || sim.reset(start) != VS_OK)
    return fail("simulate: --start is not a finite pose");
  // The hand starts holding the object where it is: its center of mass and orientation.
  rt::SimulatedHand hand(rt::SimulatedHand::holding(start, shell.view()), std::move(path), a.hand_mass,
                         a.hand_stiffness, cfg.dt);
  return a.realtime ? run_realtime(a, sim, hand, m, shell.view()) : run_simulated(a, sim, hand, cfg.dt);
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
      ->check(finite_range(1e-3, 3600.0));
  c->add_option("--rate", a->rate, "Ticks per second")
      ->capture_default_str()
      ->check(finite_range(10.0, 100000.0));
  c->add_option("--csv", a->csv,
                "Write every tick: t, handle pose, object pose, force, torque, contacts, tick_us");
  c->add_option("--stiffness", a->stiffness,
                "Contact stiffness of the whole shell, N/m (default: 10 x --max-stiffness)")
      ->check(finite_positive());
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
      ->check(finite_positive());
  c->add_option("--max-torque", a->max_torque, "Device torque limit, N m")
      ->capture_default_str()
      ->check(finite_positive());
  c->add_option("--max-stiffness", a->max_stiffness, "Device stiffness limit, N/m")
      ->capture_default_str()
      ->check(finite_positive());
  c->add_option("--max-force-rate", a->max_force_rate, "Largest change of the output, N/s (0: unlimited)")
      ->capture_default_str()
      ->check(finite_non_negative());
  c->add_option(
       "--device", a->device,
       "impedance (the hand moves the handle) or admittance (the hand's force moves a virtual handle)")
      ->capture_default_str()
      ->check(CLI::IsMember({"impedance", "admittance"}));
  c->add_option("--handle-mass", a->handle_mass, "Admittance: the virtual handle's mass, kg")
      ->capture_default_str()
      ->check(finite_positive());
  c->add_option("--handle-damping", a->handle_damping, "Admittance: the virtual handle's damping, N s/m")
      ->capture_default_str()
      ->check(finite_non_negative());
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

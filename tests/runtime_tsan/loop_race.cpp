// The loop thread against an application thread that publishes scene changes and reads outputs and statistics
// as fast as it can, for an impedance and an admittance device: under ThreadSanitizer any data race between
// the two threads is reported (and fails the run). Usage: loop_race VOXMAP.vxm SHELL.vps
#include <voxshell/haptic_loop.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>
#include <voxshell/voxshell.hpp>

namespace {

std::vector<char> read_all(const char* path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

struct Hand {
  std::atomic<uint64_t> calls{0};
  vs_body_state handle{};
  static int read(void* u, vs_body_state* h) {
    auto* self = static_cast<Hand*>(u);
    self->calls.fetch_add(1);
    *h = self->handle;  // only the loop's thread touches handle
    return 0;
  }
  static void write(void* u, const double*, const double*) { static_cast<Hand*>(u)->calls.fetch_add(1); }
  static int read_wrench(void* u, double f[3], double m[3]) {
    static_cast<Hand*>(u)->calls.fetch_add(1);
    f[0] = 0, f[1] = 0, f[2] = -0.5, m[0] = m[1] = m[2] = 0;
    return 0;
  }
  static void write_pose(void* u, const vs_body_state* h) {
    auto* self = static_cast<Hand*>(u);
    self->calls.fetch_add(1);
    self->handle = *h;
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: loop_race VOXMAP.vxm SHELL.vps\n");
    return 2;
  }
  const std::vector<char> map_bytes = read_all(argv[1]), shell_bytes = read_all(argv[2]);
  vs_voxmap map;
  vs_pointshell shell;
  if (vs_voxmap_open(map_bytes.data(), map_bytes.size(), VS_VERIFY_PAYLOAD, &map) != VS_OK ||
      vs_pointshell_open(shell_bytes.data(), shell_bytes.size(), VS_VERIFY_PAYLOAD, &shell) != VS_OK) {
    std::fprintf(stderr, "loop_race: cannot open %s or %s\n", argv[1], argv[2]);
    return 1;
  }
  for (uint32_t style : {uint32_t(VS_DEVICE_IMPEDANCE), uint32_t(VS_DEVICE_ADMITTANCE)}) {
    vs_sim_config cfg{};
    cfg.dt = 1e-3;
    cfg.contact_stiffness = 2000;
    cfg.limits = {5, 0.5, 1000, 5000, 0, {0, 0, 0}};
    cfg.handle = {0.2, 1e-3, 10, 0.01};
    cfg.threads = style == VS_DEVICE_IMPEDANCE ? 2 : 1;  // the contact pool's hand-offs too
    voxshell::rt::Sim sim;
    const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}};
    if (sim.create(cfg, shell) != VS_OK || sim.add_voxmap(map, identity) != VS_OK ||
        sim.reset(identity) != VS_OK) {
      std::fprintf(stderr, "loop_race: the scene was refused\n");
      return 1;
    }
    Hand hand;
    hand.handle.q[0] = 1;
    vs_device dev{};
    dev.user = &hand;
    dev.style = style;
    dev.read = &Hand::read;
    dev.write = &Hand::write;
    dev.read_wrench = &Hand::read_wrench;
    dev.write_pose = &Hand::write_pose;
    voxshell::rt::Loop loop;
    if (loop.create(sim, dev, 1000) != VS_OK || loop.start() != VS_OK) {
      std::fprintf(stderr, "loop_race: the loop did not start\n");
      return 1;
    }
    vs_scene_update u{};
    u.count = 1;
    vs_sim_output out;
    // Until the loop has run 300 ticks (however slowly the sanitizer lets it), or a minute has passed.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    for (int k = 0; loop.stats().ticks < 300 && std::chrono::steady_clock::now() < give_up; ++k) {
      u.active[0] = (k / 200) % 2 == 0;
      u.poses[0] = identity;
      u.poses[0].p[0] = 1e-4 * (k % 10);
      loop.publish(u);
      loop.latest(out);
    }
    loop.stop();
    const vs_loop_stats st = loop.stats();
    if (st.ticks < 300 || hand.calls.load() < 2 * st.ticks - 2) {
      std::fprintf(stderr, "loop_race: the loop did not run (%llu ticks)\n", (unsigned long long)st.ticks);
      return 1;
    }
    std::printf("loop_race: %s device, %llu ticks, %llu scene updates taken: no race reported\n",
                style == VS_DEVICE_IMPEDANCE ? "impedance" : "admittance", (unsigned long long)st.ticks,
                (unsigned long long)st.updates);
  }
  return 0;
}

// A complete driver-side program in C++: open a voxmap (the static obstacle) and a point shell (the held
// object) with the runtime's C++ layer, attach the kernel's layouts by its policy, and run the haptic tick
// (vs_sim: contacts, virtual coupling, the held object's dynamics, clamped output) for one second at 1 kHz
// against a simulated hand that pushes the object into the obstacle. Copy it to start a driver: replace the
// simulated hand by the device's read and write.
//
//   voxshell voxelize examples/spot.obj -o spot.vxm --resolution 64
//   voxshell pointshell examples/spot.obj -o spot.vps --points 5000 --mass 0.2
//   haptic_tick_cpp spot.vxm spot.vps
//
// Build against the installed runtime: find_package(voxshell), link voxshell::runtime.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <voxshell/simulated_hand.hpp>
#include <voxshell/voxshell.hpp>

namespace {

bool read_file(const char* path, std::string& bytes) {
  std::ifstream in(path, std::ios::binary);
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return bool(in) || in.eof();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s VOXMAP.vxm SHELL.vps\n", argv[0]);
    return 2;
  }
  std::string map_bytes, shell_bytes;
  if (!read_file(argv[1], map_bytes) || !read_file(argv[2], shell_bytes)) {
    std::fprintf(stderr, "cannot read the files\n");
    return 1;
  }
  voxshell::rt::Voxmap map;
  voxshell::rt::PointShell shell;
  vs_status s = map.open(map_bytes.data(), map_bytes.size());
  if (s == VS_OK) s = shell.open(shell_bytes.data(), shell_bytes.size());
  if (s == VS_OK) s = map.attach_layouts();
  if (s == VS_OK) s = shell.attach_layouts();
  if (s != VS_OK) {
    std::fprintf(stderr, "open: %s\n", vs_status_message(s));
    return 1;
  }
  // A desktop device at 1 kHz: 10 N, 1 N m, its stiffest spring 2000 N/m.
  vs_sim_config config{};
  config.dt = 1e-3;
  config.contact_stiffness = 20000;
  config.limits = {10, 1, 2000, 5000, 0, {0, 0, 0}};
  voxshell::rt::Sim sim;
  if ((s = sim.create(config, shell.view())) != VS_OK) {
    std::fprintf(stderr, "sim: %s\n", vs_status_message(s));
    return 1;
  }
  // The shell starts beside the obstacle (a width away along +x) and the hand pushes it 90 % of a width in.
  const double width = shell.view().bbox_max[0] - shell.view().bbox_min[0];
  const vs_pose identity{{0, 0, 0}, {1, 0, 0, 0}}, start{{width, 0, 0}, {1, 0, 0, 0}};
  sim.add_voxmap(map.view(), identity);
  sim.reset(start);
  voxshell::rt::SimulatedHand hand(voxshell::rt::SimulatedHand::holding(start, shell.view()),
                                   {{0, {0, 0, 0}}, {0.5, {-0.9 * width, 0, 0}}}, 0.1, 300, config.dt);
  vs_sim_output out{};
  double largest = 0;
  for (int k = 1; k <= 1000; ++k) {
    if ((s = sim.tick(hand.handle(), out)) != VS_OK) {
      std::fprintf(stderr, "tick %d: %s\n", k, vs_status_message(s));
      return 1;
    }
    hand.rendered(k * config.dt, out.force);  // the device renders the force; the hand feels it
    largest = std::fmax(largest, std::sqrt(out.force[0] * out.force[0] + out.force[1] * out.force[1] +
                                           out.force[2] * out.force[2]));
  }
  std::printf("after 1 s: force %.4g %.4g %.4g N, contacts %u, largest force %.4g N (limit %.4g)\n",
              out.force[0], out.force[1], out.force[2], out.contacts, largest, config.limits.max_force);
  return out.error ? 1 : 0;
}

// The C++ layer against the installed runtime: headers alone, voxshell::runtime linked.
#include <cstdio>
#include <voxshell/voxshell.hpp>

int main() {
  voxshell::rt::Sim sim;
  vs_pointshell shell{};
  vs_sim_config config{};
  // An empty shell view and a zero configuration are refused, not crashed on.
  if (sim.create(config, shell) != VS_ERR_INVALID_ARGUMENT || sim) {
    std::fprintf(stderr, "a zero configuration must be refused\n");
    return 1;
  }
  std::printf("runtime C++ consumer: ok\n");
  return 0;
}

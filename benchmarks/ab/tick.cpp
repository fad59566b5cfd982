// The A/B harness's timer (benchmarks/ab/run compiles it against each revision's runtime/ sources): ticks of
// vs_contact_pair on one scene from files, one core.
//   tick MAP.vxm SHELL.vps LAYOUT MODE REPEATS
//   LAYOUT: file | blocks | bricks | both (the shell's blocks and the voxmap's bricks); MODE: nearest |
//   trilinear. Environment: VS_AB_ALTERNATE=1 flips VS_CONTACT_REVERSE every tick (revisions that have it),
//   VS_AB_CLEARANCE=1 attaches the voxmap's clearance (revisions that have it).
// Prints: median, 10th percentile and minimum ns a shell point, contacts, force.
#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "voxshell/contact.h"

namespace {

char* huge_alloc(size_t size) {
  const size_t h = size_t(2) << 20, rounded = (size + h - 1) / h * h;
  char* p = static_cast<char*>(std::aligned_alloc(h, rounded));
  if (!p) std::exit(2);
  madvise(p, rounded, MADV_HUGEPAGE);
  std::memset(p, 0, rounded);
  return p;
}

std::string slurp(const char* path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: tick MAP.vxm SHELL.vps file|blocks|bricks|both nearest|trilinear REPEATS\n");
    return 2;
  }
  const std::string mb = slurp(argv[1]), sb = slurp(argv[2]), layout = argv[3];
  const bool trilinear = std::string(argv[4]) == "trilinear";
  const int repeats = std::max(1, std::atoi(argv[5]));
  char* mp = huge_alloc(mb.size());
  std::memcpy(mp, mb.data(), mb.size());
  char* sp = huge_alloc(sb.size());
  std::memcpy(sp, sb.data(), sb.size());
  vs_voxmap map;
  vs_pointshell shell;
  if (vs_voxmap_open(mp, mb.size(), 0, &map) != VS_OK ||
      vs_pointshell_open(sp, sb.size(), 0, &shell) != VS_OK) {
    std::fprintf(stderr, "tick: cannot open %s or %s\n", argv[1], argv[2]);
    return 1;
  }
  std::vector<unsigned char> blocks;
  if (layout == "blocks" || layout == "both") {
    blocks.resize(vs_pointshell_blocks_size(&shell));
    vs_pointshell_attach_blocks(&shell, blocks.data(), blocks.size());
  }
  if (layout == "bricks" || layout == "both") {
    const size_t n = vs_voxmap_bricks_size(&map);
    vs_voxmap_attach_bricks(&map, huge_alloc(n), n);
  }
#ifdef VS_AB_HAVE_CLEARANCE
  std::vector<uint8_t> clearance;
  if (std::getenv("VS_AB_CLEARANCE")) {
    clearance.resize(vs_voxmap_clearance_size(&map));
    vs_voxmap_attach_clearance(&map, clearance.data(), clearance.size());
  }
#endif
  vs_contact_params params{};
  params.stiffness = 1000;
  params.depth_mode = trilinear ? VS_DEPTH_TRILINEAR : VS_DEPTH_NEAREST;
  const bool alternate = std::getenv("VS_AB_ALTERNATE") != nullptr;
  const vs_pose pose{{0.01, -0.02, 0.03}, {1, 0, 0, 0}};
  std::vector<double> t;
  vs_contact_result r{};
  for (int k = 0; k < repeats; ++k) {
#ifdef VS_AB_HAVE_REVERSE
    if (alternate) params.flags ^= VS_CONTACT_REVERSE;
#else
    (void)alternate;
#endif
    const auto t0 = std::chrono::steady_clock::now();
    vs_contact_pair(&map, &shell, &pose, &params, &r);
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  const double n = shell.point_count;
  std::printf("med %.3f p10 %.3f min %.3f ns/pt  contacts %u  f %.6g %.6g %.6g\n", t[t.size() / 2] * 1e9 / n,
              t[t.size() / 10] * 1e9 / n, t[0] * 1e9 / n, r.contacts, r.force[0], r.force[1], r.force[2]);
  return 0;
}

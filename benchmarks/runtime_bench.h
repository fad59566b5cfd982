// The contact kernels' cost (`voxshell bench runtime`): nanoseconds per shell point per tick of the runtime's
// kernels (voxshell/contact.h), side by side, on a synthetic scene built in memory: a box voxmap of about
// G^3 voxels and an N-point sphere shell sunk wholly inside it, so that every point is read and in contact.
// Medians of R ticks; with T threads the hierarchy's subtrees are shared out through the runtime's contact
// pool and a tick ends when the last thread is done.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/status.h"
#include "voxshell/voxmap.h"

namespace voxshell::bench {

struct RuntimeBenchOptions {
  std::vector<size_t> points{100000};
  std::vector<int> grids{128};
  std::vector<int> threads{1};
  // auto (what vs_contact_pair() does by default), all, or one of runtime_kernels().
  std::string kernel = "auto";
  vs_encoding encoding = VS_ENCODING_F32;
  int repeats = 200;
  std::string save_scene;  // a folder: also write each scene there as scene_G_N_E.vxm and .vps
};

// The sweep: 1k to 1M points against 64^3 to 512^3 grids, one thread and all the machine's.
void set_sweep(RuntimeBenchOptions& options);

// The kernel choices measured: scalar, simd (the files' layouts), simd_blocks (the shell's compact blocks),
// simd_bricks (the voxmap's bricks), simd_blocks_bricks (both), simd_blocks_bricks_i16 (both, an f32
// voxmap's bricks rounded to int16).
const std::vector<std::string>& runtime_kernels();

struct TickTiming {
  double ns_per_point = 0, tick_us_median = 0, tick_us_p99 = 0;
};

struct RuntimeRow {
  uint32_t points = 0, grid[3] = {0, 0, 0};
  int threads = 1;
  std::string kernel, encoding;
  uint32_t contacts = 0;
  double bricks_error_voxels = 0;  // the int16 bricks' rounding, voxels (0 for exact bricks)
  TickTiming nearest, trilinear;
};

// Every row the options ask for, handed to on_row as it is measured. A SIMD choice on a CPU without a SIMD
// kernel, and int16 bricks of an i16 voxmap (they are its own), are skipped.
StatusOr<std::vector<RuntimeRow>> measure_runtime(const RuntimeBenchOptions& options,
                                                  const std::function<void(const RuntimeRow&)>& on_row);

nlohmann::json runtime_row_json(const RuntimeRow& row);
// One row: its fields at the top level (ns_per_point is the nearest mode's); several: {"rows": [...]}.
nlohmann::json runtime_json(const std::vector<RuntimeRow>& rows);
// A line on the int16 bricks' rounding when the rows measured it, else empty.
std::string runtime_rounding_note(const std::vector<RuntimeRow>& rows);
std::string runtime_table_header();
std::string runtime_table_row(const RuntimeRow& row);

}  // namespace voxshell::bench

// Shared glue for the subcommands: one-line errors, progress on a terminal.
#pragma once
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/progress.h"
#include "core/stage_timer.h"
#include "core/status.h"
#include "core/warning.h"
#include "formats/mesh.h"
#include "voxshell/pointshell.h"
#include "voxshell/voxmap.h"
#include "voxshell/voxshell.hpp"

namespace voxshell::cli {

// Prints "voxshell: error: MESSAGE" on one line to stderr and returns the exit code for it.
int fail(const std::string& message, int code = 1);
// The same for a library status: its message, and the command-line option its field() is (--voxel-size for
// voxel_size); exit code 2 for a bad option, 130 for a cancellation, 1 otherwise.
int fail(const Status& s);

// Refuses, before any work is done, an output path (given as `option`) that is one of the inputs (after
// resolving links), a directory, a FIFO, a device or a socket. Returns 0 or the exit code (2) of the error
// it printed.
int check_output(const std::string& out, const std::vector<std::string>& inputs, const char* option);

// CLI11's Range, PositiveNumber and NonNegativeNumber let NaN through (every comparison with it is false)
// and take infinity: these accept finite numbers only.
CLI::Validator finite_range(double lo, double hi);
CLI::Validator finite_positive();      // > 0
CLI::Validator finite_non_negative();  // >= 0

// --uri-root DIR: the folder glTF buffer URIs may reach (default: the glTF file's own).
void add_mesh_read_options(CLI::App* command, MeshReadOptions& options);

// The command-line option for a field of the library's options: "--" and the field with '_' as '-'.
std::string option_for_field(const std::string& field);

// Prints each warning as "voxshell: warning: SOURCE: MESSAGE", with this command line's advice for its code.
void print_warnings(const std::string& source, const Warnings& warnings);

// Reads a voxmap and a point shell into the runtime's owning views, fully verified. Returns 0, or the exit
// code of the one-line error it printed.
int open_voxmap_and_shell(const std::string& map_path, const std::string& shell_path, rt::Voxmap& map,
                          rt::PointShell& shell);

// "tx ty tz qw qx qy qz", exactly seven numbers.
bool parse_pose(const std::string& text, vs_pose* pose);

// At most `threads` worker threads while the result lives (0: all cores).
std::unique_ptr<tbb::global_control> limit_threads(int threads);

// Each stage's time on stderr, and their total (followed by `after_total`): what -v prints.
void print_stage_seconds(const StageSeconds& stages, const std::string& after_total = "");

// A progress callback that draws on stderr when it is a terminal, and stays silent otherwise.
ProgressFn terminal_progress();

// Each subcommand registers itself and sets the function that runs it.
using Runner = std::function<int()>;
void add_check(CLI::App& app, Runner& run);
void add_voxelize(CLI::App& app, Runner& run);
void add_inspect(CLI::App& app, Runner& run);
void add_query(CLI::App& app, Runner& run);
void add_slice(CLI::App& app, Runner& run);
void add_export(CLI::App& app, Runner& run);
void add_pointshell(CLI::App& app, Runner& run);
void add_force(CLI::App& app, Runner& run);
void add_bench(CLI::App& app, Runner& run);
void add_simulate(CLI::App& app, Runner& run);

}  // namespace voxshell::cli

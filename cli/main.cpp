// voxshell: offline tools for Voxmap-PointShell haptic rendering. One file per subcommand in this folder.
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <sstream>

#include "cli/common.h"
#include "formats/atomic_file.h"
#include "voxshell/version.h"

namespace voxshell::cli {

int fail(const std::string& message, int code) {
  std::string one_line = message;
  for (char& c : one_line)
    if (c == '\n') c = ' ';
  std::fprintf(stderr, "voxshell: error: %s\n", one_line.c_str());
  return code;
}

int check_output(const std::string& out, const std::vector<std::string>& inputs, const char* option) {
  auto target = resolve_output(out, inputs);
  return target.ok() ? 0 : fail(target.status().message() + " (option " + option + ")", 2);
}

namespace {

// A finite number in [lo, hi] (an empty message), or what is wrong with the text.
std::string finite_in(const std::string& text, double lo, double hi, bool open_low) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end) return "'" + text + "' is not a number";
  if (!std::isfinite(v) || errno == ERANGE) return "'" + text + "' is not a finite number";
  if (v < lo || v > hi || (open_low && v == lo)) {
    std::ostringstream range;
    range << "'" << text << "' is not in " << (open_low ? "(" : "[") << lo << ", " << hi << "]";
    return range.str();
  }
  return {};
}

}  // namespace

CLI::Validator finite_range(double lo, double hi) {
  std::ostringstream name;
  name << "FINITE in [" << lo << ", " << hi << "]";
  return CLI::Validator([lo, hi](std::string& s) { return finite_in(s, lo, hi, false); }, name.str());
}

CLI::Validator finite_positive() {
  return CLI::Validator([](std::string& s) { return finite_in(s, 0, HUGE_VAL, true); }, "FINITE > 0");
}

CLI::Validator finite_non_negative() {
  return CLI::Validator([](std::string& s) { return finite_in(s, 0, HUGE_VAL, false); }, "FINITE >= 0");
}

void add_mesh_read_options(CLI::App* command, MeshReadOptions& options) {
  command
      ->add_option("--uri-root", options.uri_root,
                   "Folder a glTF's buffer URIs may reach (default: the glTF file's own folder)")
      ->check(CLI::ExistingDirectory);
}

std::string option_for_field(const std::string& field) {
  std::string flag = "--" + field;
  for (char& c : flag)
    if (c == '_') c = '-';
  return flag;
}

int fail(const Status& s) {
  if (s.code() == Code::kCancelled) return fail(s.message(), 130);
  if (s.field().empty()) return fail(s.message(), 1);
  return fail(s.message() + " (option " + option_for_field(s.field()) + ")",
              s.code() == Code::kInvalidInput ? 2 : 1);
}

void print_warnings(const std::string& source, const Warnings& warnings) {
  for (const Warning& w : warnings) {
    const char* advice = w.code == WarningCode::kFloodFillLeak    ? "; rerun with --sign winding"
                         : w.code == WarningCode::kDefaultDensity ? "; give --density or --mass"
                                                                  : "";
    std::fprintf(stderr, "voxshell: warning: %s: %s%s\n", source.c_str(), w.message.c_str(), advice);
  }
}

int open_voxmap_and_shell(const std::string& map_path, const std::string& shell_path, rt::Voxmap& map,
                          rt::PointShell& shell) {
  auto mb = read_file_bytes(map_path);
  if (!mb.ok()) return fail(mb.status());
  vs_status st = map.open(mb->data(), mb->size());
  if (st != VS_OK) return fail(map_path + ": " + vs_status_message(st) + " (expected a .vxm voxmap)");
  auto sb = read_file_bytes(shell_path);
  if (!sb.ok()) return fail(sb.status());
  st = shell.open(sb->data(), sb->size());
  if (st != VS_OK) return fail(shell_path + ": " + vs_status_message(st) + " (expected a .vps point shell)");
  return 0;
}

bool parse_pose(const std::string& text, vs_pose* pose) {
  std::istringstream in(text);
  std::string extra;
  if (!(in >> pose->p[0] >> pose->p[1] >> pose->p[2] >> pose->q[0] >> pose->q[1] >> pose->q[2] >>
        pose->q[3]) ||
      (in >> extra))
    return false;
  double q2 = 0, sum = 0;
  for (int i = 0; i < 4; ++i) q2 += pose->q[i] * pose->q[i];
  for (int i = 0; i < 3; ++i) sum += pose->p[i];
  return std::isfinite(sum) && std::isfinite(q2) && q2 > 1e-12;  // a rotation: a quaternion that normalizes
}

std::unique_ptr<tbb::global_control> limit_threads(int threads) {
  if (threads <= 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
}

void print_stage_seconds(const StageSeconds& stages, const std::string& after_total) {
  double total = 0;
  for (const auto& [stage, sec] : stages) {
    std::fprintf(stderr, "  %-18s %8.3f s\n", stage.c_str(), sec);
    total += sec;
  }
  std::fprintf(stderr, "  %-18s %8.3f s%s\n", "total", total, after_total.c_str());
}

ProgressFn terminal_progress() {
  if (!::isatty(2)) return nullptr;
  return [](const std::string& stage, double f) {
    std::fprintf(stderr, "\r\033[K%-24s %5.1f%%", stage.c_str(), 100.0 * f);
    if (f >= 1.0) std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    return true;
  };
}

}  // namespace voxshell::cli

int main(int argc, char** argv) {
  using namespace voxshell::cli;
  CLI::App app{"voxshell: voxmaps and point shells for Voxmap-PointShell haptic rendering"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "voxshell " VS_VERSION_STRING);
  voxshell::install_temp_cleanup();
  Runner run;
  add_check(app, run);
  add_voxelize(app, run);
  add_pointshell(app, run);
  add_inspect(app, run);
  add_query(app, run);
  add_slice(app, run);
  add_export(app, run);
  add_force(app, run);
  add_bench(app, run);
  add_simulate(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(std::string(e.what()) + " (see voxshell --help)", 2);
  }
  // Every subcommand runs inside this handler: an exhausted allocation, an exception from TBB or a library
  // ends as one line and a non-zero exit, never std::terminate.
  try {
    return run ? run() : 2;
  } catch (const std::bad_alloc&) {
    return fail("out of memory (try a smaller grid, fewer points or --threads 1)", 3);
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what(), 4);
  } catch (...) {
    return fail("internal error: an unknown exception", 4);
  }
}

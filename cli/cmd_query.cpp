// voxshell query VOXMAP --points FILE|- [--interp nearest|trilinear]: depth at points, "x y z depth" per
// line.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/common.h"
#include "formats/atomic_file.h"
#include "voxshell/voxmap.h"

namespace voxshell::cli {
namespace {

int run_query(const std::string& path, const std::string& points, const std::string& interp) {
  auto bytes = read_file_bytes(path);
  if (!bytes.ok()) return fail(bytes.status());
  vs_voxmap m;
  const vs_status st = vs_voxmap_open(bytes->data(), bytes->size(), VS_VERIFY_PAYLOAD, &m);
  if (st != VS_OK) return fail(path + ": " + vs_status_message(st) + " (not a valid .vxm voxmap)");
  std::istringstream file;
  std::istream* in = &std::cin;
  if (points != "-") {
    auto text = read_file_bytes(points);
    if (!text.ok()) return fail(text.status().message() + " (the points file)");
    file.str(std::move(text.value()));
    in = &file;
  }
  const bool tri = interp == "trilinear";
  std::string line;
  size_t lineno = 0;
  std::string out;
  while (std::getline(*in, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ss(line);
    double p[3];
    if (!(ss >> p[0] >> p[1] >> p[2]) || !std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      return fail((points == "-" ? std::string("<stdin>") : points) + ":" + std::to_string(lineno) +
                  ": expected three finite numbers 'x y z'");
    const float d = tri ? vs_voxmap_sample_trilinear(&m, p) : vs_voxmap_sample_nearest(&m, p);
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g %.9g\n", p[0], p[1], p[2], double(d));
    out += buf;
    if (out.size() > (1 << 16)) {
      std::fwrite(out.data(), 1, out.size(), stdout);
      out.clear();
    }
  }
  std::fwrite(out.data(), 1, out.size(), stdout);
  return 0;
}

}  // namespace

void add_query(CLI::App& app, Runner& run) {
  struct A {
    std::string map, points, interp = "nearest";
  };
  auto a = std::make_shared<A>();
  CLI::App* c =
      app.add_subcommand("query", "Signed distance of a voxmap at points (lines 'x y z', mesh units)");
  c->add_option("voxmap", a->map, "A .vxm voxmap")->required();
  c->add_option("--points", a->points, "File of 'x y z' lines, or - for standard input")->required();
  c->add_option("--interp", a->interp, "nearest (the voxel that contains the point) or trilinear")
      ->check(CLI::IsMember({"nearest", "trilinear"}))
      ->capture_default_str();
  c->callback([a, &run] { run = [a] { return run_query(a->map, a->points, a->interp); }; });
}

}  // namespace voxshell::cli

// voxshell slice VOXMAP --axis x|y|z --at F -o OUT.png: a colour-mapped slice with a colour bar
// (formats/voxmap_slice.h).
#include <cstdio>

#include "cli/common.h"
#include "formats/png_image.h"
#include "formats/voxmap_file.h"
#include "formats/voxmap_slice.h"

namespace voxshell::cli {
namespace {

int run_slice(const std::string& path, const std::string& axis, double at, const std::string& out) {
  if (int rc = check_output(out, {path}, "--output")) return rc;
  auto map = read_voxmap(path);
  if (!map.ok()) return fail(map.status());
  const int ax = axis == "x" ? 0 : (axis == "y" ? 1 : 2);
  const VoxmapSlice s = render_slice(map.value(), ax, at);
  if (Status st = write_png(s.image, out); !st.ok()) return fail(st);
  std::printf("%s: %s slice %u of %u, %dx%d pixels\n", out.c_str(), axis.c_str(), s.index, map->dims[ax],
              s.image.width, s.image.height);
  return 0;
}

}  // namespace
void add_slice(CLI::App& app, Runner& run) {
  struct A {
    std::string map, axis = "z", out;
    double at = 0.5;
  };
  auto a = std::make_shared<A>();
  CLI::App* c = app.add_subcommand("slice", "Render one slice of a voxmap as a colour-mapped PNG");
  c->add_option("voxmap", a->map, "A .vxm voxmap")->required();
  c->add_option("--axis", a->axis, "Slice normal: x, y or z")
      ->check(CLI::IsMember({"x", "y", "z"}))
      ->capture_default_str();
  c->add_option("--at", a->at, "Position in 0..1 of the grid's extent")
      ->check(finite_range(0.0, 1.0))
      ->capture_default_str();
  c->add_option("-o,--output", a->out, "Output PNG")->required();
  c->callback([a, &run] { run = [a] { return run_slice(a->map, a->axis, a->at, a->out); }; });
}

}  // namespace voxshell::cli

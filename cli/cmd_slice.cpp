// voxshell slice VOXMAP --axis x|y|z --at F -o OUT.png: a colour-mapped slice with a colour bar.
// Inside (positive) runs dark red to yellow with depth, outside (negative) dark to light blue with distance,
// surface voxels are green, and the clamped far exterior is grey.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cli/common.h"
#include "formats/png_image.h"
#include "formats/voxmap_file.h"

namespace voxshell::cli {
namespace {

struct Rgb {
  uint8_t r, g, b;
};

Rgb lerp(Rgb a, Rgb b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  return {uint8_t(a.r + (b.r - a.r) * t), uint8_t(a.g + (b.g - a.g) * t), uint8_t(a.b + (b.b - a.b) * t)};
}

Rgb colour(double v, double vmin, double vmax) {
  if (v > 0) return lerp({110, 0, 0}, {255, 235, 60}, vmax > 0 ? v / vmax : 0);
  if (v <= vmin && vmin < 0) return {70, 70, 70};
  return lerp({170, 220, 255}, {10, 30, 120}, vmin < 0 ? v / vmin : 0);
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

int run_slice(const std::string& path, const std::string& axis, double at, const std::string& out) {
  auto map_or = read_voxmap(path);
  if (!map_or.ok()) return fail(map_or.status());
  const VoxmapData& m = map_or.value();
  const int ax = axis == "x" ? 0 : (axis == "y" ? 1 : 2);
  const int ua = ax == 0 ? 1 : 0, va = ax == 2 ? 1 : 2;  // image axes: u to the right, v up
  const uint32_t slice = std::min<uint32_t>(m.dims[ax] - 1, uint32_t(std::floor(at * m.dims[ax])));
  const int w = int(m.dims[ua]), h = int(m.dims[va]);
  const int scale = std::max(1, 512 / std::max(w, h));
  double vmin = 0, vmax = 0;
  for (float v : m.values) {
    vmin = std::min(vmin, double(v));
    vmax = std::max(vmax, double(v));
  }
  const int bar_w = 24, margin = 12, label_w = 90;
  const int img_w = w * scale + margin * 3 + bar_w + label_w,
            img_h = std::max(h * scale, 256) + 2 * margin + 24;
  RgbImage img(img_w, img_h);
  std::fill(img.rgb.begin(), img.rgb.end(), uint8_t(255));
  uint32_t idx[3];
  idx[ax] = slice;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      idx[ua] = uint32_t(x);
      idx[va] = uint32_t(y);
      const size_t v = idx[0] + size_t(m.dims[0]) * (idx[1] + size_t(m.dims[1]) * idx[2]);
      const Rgb c = m.classes[v] == VS_VOXEL_SURFACE ? Rgb{40, 200, 60} : colour(m.values[v], vmin, vmax);
      for (int sy = 0; sy < scale; ++sy)
        for (int sx = 0; sx < scale; ++sx)
          img.set(margin + x * scale + sx, margin + (h - 1 - y) * scale + sy, c.r, c.g, c.b);
    }
  // Colour bar, vmax at the top.
  const int bx = margin * 2 + w * scale, by = margin, bh = img_h - 2 * margin - 24;
  for (int y = 0; y < bh; ++y) {
    const double v = vmax - (vmax - vmin) * y / std::max(1, bh - 1);
    const Rgb c = colour(v, vmin - 1e-300, vmax);
    for (int x = 0; x < bar_w; ++x) img.set(bx + x, by + y, c.r, c.g, c.b);
  }
  const int lx = bx + bar_w + 4;
  img.text(lx, by, fmt(vmax), 2, 0, 0, 0);
  if (vmax > 0 && vmin < 0) img.text(lx, by + int(bh * vmax / (vmax - vmin)) - 6, "0", 2, 0, 0, 0);
  img.text(lx, by + bh - 14, fmt(vmin), 2, 0, 0, 0);
  const std::string caption = axis + " slice " + std::to_string(slice) + "/" + std::to_string(m.dims[ax]) +
                              "  inside +, outside -, surface green";
  img.text(margin, img_h - 20, caption, 1, 0, 0, 0);
  if (Status s = write_png(img, out); !s.ok()) return fail(s);
  std::printf("%s: %s slice %u of %u, %dx%d pixels\n", out.c_str(), axis.c_str(), slice, m.dims[ax], img_w,
              img_h);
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
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c->add_option("-o,--output", a->out, "Output PNG")->required();
  c->callback([a, &run] { run = [a] { return run_slice(a->map, a->axis, a->at, a->out); }; });
}

}  // namespace voxshell::cli

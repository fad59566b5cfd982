#include "formats/voxmap_slice.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace voxshell {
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

}  // namespace

VoxmapSlice render_slice(const VoxmapData& m, int axis, double at) {
  const int ax = axis;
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
  const std::string caption = std::string(1, char('x' + ax)) + " slice " + std::to_string(slice) + "/" +
                              std::to_string(m.dims[ax]) + "  inside +, outside -, surface green";
  img.text(margin, img_h - 20, caption, 1, 0, 0, 0);
  VoxmapSlice out{std::move(img), slice};
  return out;
}

}  // namespace voxshell

#include "formats/png_image.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_easy_font.h>
#include <stb_image_write.h>

#include <algorithm>

#include "formats/atomic_file.h"

namespace voxshell {

void RgbImage::text(int x, int y, const std::string& s, int scale, uint8_t r, uint8_t g, uint8_t b) {
  // stb_easy_font emits axis-aligned quads (4 vertices of 16 bytes: x, y, z floats and a colour).
  std::vector<char> buf(s.size() * 300 + 64);
  const int quads =
      stb_easy_font_print(0, 0, const_cast<char*>(s.c_str()), nullptr, buf.data(), int(buf.size()));
  for (int q = 0; q < quads; ++q) {
    const float* v0 = reinterpret_cast<const float*>(buf.data() + q * 64);
    const float* v2 = reinterpret_cast<const float*>(buf.data() + q * 64 + 32);
    const int x0 = int(v0[0]), y0 = int(v0[1]), x1 = int(v2[0]), y1 = int(v2[1]);
    for (int yy = y0 * scale; yy < y1 * scale; ++yy)
      for (int xx = x0 * scale; xx < x1 * scale; ++xx) set(x + xx, y + yy, r, g, b);
  }
}

Status write_png(const RgbImage& image, const std::string& path) {
  int len = 0;
  unsigned char* png =
      stbi_write_png_to_mem(image.rgb.data(), image.width * 3, image.width, image.height, 3, &len);
  if (!png) return {Code::kInternal, path + ": PNG encoding failed"};
  Status s = write_file_atomic(path, png, size_t(len));
  STBIW_FREE(png);
  return s;
}

}  // namespace voxshell

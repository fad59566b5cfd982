// RGB images written as PNG (stb_image_write), with text drawn by stb_easy_font.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace voxshell {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // row-major, top row first
  RgbImage(int w, int h) : width(w), height(h), rgb(size_t(w) * h * 3, 0) {}
  void set(int x, int y, uint8_t r, uint8_t g, uint8_t b) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    uint8_t* p = &rgb[(size_t(y) * width + x) * 3];
    p[0] = r;
    p[1] = g;
    p[2] = b;
  }
  // Draws text with its top-left corner at (x, y), each font pixel `scale` image pixels.
  void text(int x, int y, const std::string& s, int scale, uint8_t r, uint8_t g, uint8_t b);
};

Status write_png(const RgbImage& image, const std::string& path);

}  // namespace voxshell

// libFuzzer target: every mesh reader (OBJ, STL, PLY, OFF: voxshell's own; glTF and GLB through tinygltf's
// JSON and Draco) must return a mesh or a status for any bytes, in bounded time and memory. The first byte
// picks the format; the rest is the file. Parsed from memory: a glTF's URIs resolve under a folder that does
// not exist, so none is read.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "formats/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* kExt[] = {"obj", "stl", "ply", "off", "gltf", "glb"};
  const std::string ext = kExt[data[0] % 6];
  const std::string path = "/nonexistent-voxshell-fuzz/input." + ext;
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  auto mesh = voxshell::parse_mesh(bytes, path, ext);
  if (mesh.ok()) {
    for (const auto& t : mesh->triangles)
      for (uint32_t v : t)
        if (v >= mesh->vertices.size()) __builtin_trap();
    for (const auto& p : mesh->vertices)
      if (!(std::abs(p.x) <= 1e12 && std::abs(p.y) <= 1e12 && std::abs(p.z) <= 1e12)) __builtin_trap();
  }
  return 0;
}

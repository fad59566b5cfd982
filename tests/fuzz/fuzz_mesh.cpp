// libFuzzer target: every mesh reader (OBJ, STL, PLY, OFF through OpenMesh; glTF and GLB through tinygltf and
// Draco) must return a mesh or a status for any bytes. The first byte picks the format; the rest is the file.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "formats/atomic_file.h"
#include "formats/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* kExt[] = {"obj", "stl", "ply", "off", "gltf", "glb"};
  const std::string path = "/tmp/voxshell-fuzz-" + std::to_string(::getpid()) + "." + kExt[data[0] % 6];
  if (!voxshell::write_file_atomic(path, data + 1, size - 1).ok()) return 0;
  auto mesh = voxshell::load_mesh(path);
  if (mesh.ok())
    for (const auto& t : mesh->triangles)
      for (uint32_t v : t)
        if (v >= mesh->vertices.size()) __builtin_trap();
  std::remove(path.c_str());
  return 0;
}

// Helpers shared by the tests: analytic meshes and the shared mesh folder.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "benchmarks/analytic_shapes.h"
#include "formats/mesh.h"

namespace voxshell::test {

// The shared test meshes (../shared/data/meshes, see its SOURCES.md): the folder named by the environment
// variable VOXSHELL_MESH_DIR, else the CMake cache entry VOXSHELL_MESH_DIR. Tests that need one skip, saying
// so, when it is absent (require_mesh()).
inline std::string mesh_dir() {
  const char* env = std::getenv("VOXSHELL_MESH_DIR");
  return env && *env ? std::string(env) : std::string(VOXSHELL_MESH_DIR);
}
inline std::string mesh_path(const std::string& name) {
  return mesh_dir() + "/" + name;
}
inline constexpr const char* kMeshDirHint =
    "the shared test meshes are missing; set VOXSHELL_MESH_DIR (environment or CMake cache) to their folder";
inline bool have_shared_meshes() {
  return std::filesystem::is_directory(mesh_dir());
}

// First statement of a test that reads the shared meshes: skips it, saying why, when they are absent.
#define VOXSHELL_REQUIRE_SHARED_MESHES()                                                               \
  do {                                                                                                 \
    if (!::voxshell::test::have_shared_meshes())                                                       \
      GTEST_SKIP() << ::voxshell::test::kMeshDirHint << " (looked in " << ::voxshell::test::mesh_dir() \
                   << ")";                                                                             \
  } while (0)

// A fresh temporary folder per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "voxshell-test-XXXXXX").string();
    path_ = ::mkdtemp(tmpl.data()) ? tmpl : std::string();
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The analytic meshes (benchmarks/analytic_shapes.h), under their test names.
using shapes::append;
using shapes::box_signed_distance;
using shapes::make_box;
using shapes::make_icosphere;

}  // namespace voxshell::test

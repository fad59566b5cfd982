// Reference outputs: the voxmaps and point shells that a fixed set of meshes and settings produce, pinned by
// the XXH64 of their file bytes, of their payload (values and classes; points, normals and hierarchy) and of
// their build parameters as JSON values (parsed and printed again by nlohmann::json, so that the way a writer
// prints a number does not count, only the number).
// A restructuring of the offline stages must keep every one byte-identical; a deliberate change of the output
// updates tests/reference_outputs.txt in the same commit, with the reason in its message.
//
// The hashes are those of the portable code paths: CMake runs this program with VOXSHELL_ISA=portable, so
// that a machine with AVX-512 (whose fused multiply-adds round differently in the EDT's last pass) produces
// the same bytes as one without.
//
// To regenerate the table after a deliberate change:
//   VOXSHELL_ISA=portable VOXSHELL_REFERENCE_OUT=tests/reference_outputs.txt
//   build/test/tests/voxshell_reference_tests
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "formats/mesh.h"
#include "formats/pointshell_file.h"
#include "formats/voxmap_file.h"
#include "pointshell/point_shell.h"
#include "tests/test_util.h"
#include "voxelizer/voxelize.h"
#include "voxshell/vps_layout.h"
#include "voxshell/vxm_layout.h"

namespace voxshell::test {
namespace {

struct Hashes {
  uint64_t file = 0, payload = 0, params = 0;
};

uint64_t get_u64(const std::string& bytes, size_t offset) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = v << 8 | uint8_t(bytes[offset + size_t(i)]);
  return v;
}

// Every number as a double: 3 and 3.0 are the same value, however a writer prints it.
void numbers_as_doubles(nlohmann::json& j) {
  if (j.is_number()) j = j.get<double>();
  if (j.is_structured())  // (a primitive iterates over itself)
    for (auto& element : j) numbers_as_doubles(element);
}

uint64_t params_hash(const std::string& bytes, size_t params_at, size_t size_offset) {
  const size_t size = size_t(get_u64(bytes, size_offset) & 0xFFFFFFFFu);
  nlohmann::json params = nlohmann::json::parse(bytes.substr(params_at, size));
  numbers_as_doubles(params);
  const std::string canonical = params.dump();
  return vs_xxh64(canonical.data(), canonical.size(), 0);
}

std::map<std::string, Hashes> read_table() {
  std::map<std::string, Hashes> table;
  std::ifstream in(VOXSHELL_SOURCE_DIR "/tests/reference_outputs.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string name, file, payload, params;
    s >> name >> file >> payload >> params;
    table[name] = {std::stoull(file, nullptr, 16), std::stoull(payload, nullptr, 16),
                   std::stoull(params, nullptr, 16)};
  }
  return table;
}

// Collects the computed hashes; written out at the end when VOXSHELL_REFERENCE_OUT names a file.
std::map<std::string, Hashes>& computed() {
  static std::map<std::string, Hashes> c;
  return c;
}

class ReferenceEnvironment : public ::testing::Environment {
 public:
  void TearDown() override {
    const char* out = std::getenv("VOXSHELL_REFERENCE_OUT");
    if (!out || computed().empty()) return;
    std::ofstream f(out);
    f << "# Reference outputs (tests/test_reference_outputs.cpp): case, XXH64 of the file, of its payload "
         "and "
         "of\n# its build parameters as JSON values.\n"
         "# Portable code paths (VOXSHELL_ISA=portable). Regenerate only for a deliberate change of the "
         "output.\n";
    for (const auto& [name, h] : computed()) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%-34s %016llx %016llx %016llx\n", name.c_str(),
                    (unsigned long long)h.file, (unsigned long long)h.payload, (unsigned long long)h.params);
      f << buf;
    }
  }
};
const auto* const kEnvironment = ::testing::AddGlobalTestEnvironment(new ReferenceEnvironment);

// hash_at: the header's payload hash; params_at, params_size_at: the build parameters and their size field.
void expect_reference(const std::string& name, const std::string& bytes, size_t hash_at, size_t params_at,
                      size_t params_size_at) {
  const Hashes got{vs_xxh64(bytes.data(), bytes.size(), 0), get_u64(bytes, hash_at),
                   params_hash(bytes, params_at, params_size_at)};
  computed()[name] = got;
  static const std::map<std::string, Hashes> table = read_table();
  const auto it = table.find(name);
  ASSERT_NE(it, table.end()) << name << ": not in tests/reference_outputs.txt";
  EXPECT_EQ(got.payload, it->second.payload) << name << ": the payload changed";
  EXPECT_EQ(got.params, it->second.params) << name << ": the build parameters changed";
  EXPECT_EQ(got.file, it->second.file) << name << ": the file bytes changed";
}

struct VoxmapCase {
  const char* name;
  const char* mesh;  // a shared mesh, or examples/ for the bundled one
  int resolution;
  vs_method method;
  SignMode sign = SignMode::kFlood;
  UnionMode union_mode = UnionMode::kAuto;
  vs_encoding encoding = VS_ENCODING_F32;
  double band_in = -1, band_out = 3;
};

std::string resolve(const std::string& mesh) {
  if (mesh.rfind("examples/", 0) == 0) return std::string(VOXSHELL_SOURCE_DIR) + "/" + mesh;
  return mesh_path(mesh);
}

const VoxmapCase kVoxmapCases[] = {
    {"spot-exact-64", "examples/spot.obj", 64, VS_METHOD_EXACT},
    {"spot-edt-64", "examples/spot.obj", 64, VS_METHOD_EDT},
    {"spot-chamfer-64", "examples/spot.obj", 64, VS_METHOD_CHAMFER},
    {"spot-chamfer5-64", "examples/spot.obj", 64, VS_METHOD_CHAMFER5},
    {"spot-exact-64-i16", "examples/spot.obj", 64, VS_METHOD_EXACT, SignMode::kFlood, UnionMode::kAuto,
     VS_ENCODING_I16},
    {"spot-exact-64-bands", "examples/spot.obj", 64, VS_METHOD_EXACT, SignMode::kFlood, UnionMode::kAuto,
     VS_ENCODING_F32, 2.5, 1.5},
    {"spot-edt-64-bands", "examples/spot.obj", 64, VS_METHOD_EDT, SignMode::kFlood, UnionMode::kAuto,
     VS_ENCODING_F32, 2.5, 1.5},
    {"spot-chamfer-64-winding", "examples/spot.obj", 64, VS_METHOD_CHAMFER, SignMode::kWinding},
    {"fandisk-exact-40", "fandisk.off", 40, VS_METHOD_EXACT},
    {"fandisk-edt-40-winding", "fandisk.off", 40, VS_METHOD_EDT, SignMode::kWinding},
    {"elephant-exact-40", "elephant-with-holes.off", 40, VS_METHOD_EXACT},
    {"elephant-edt-40-winding", "elephant-with-holes.off", 40, VS_METHOD_EDT, SignMode::kWinding},
    {"elephant-chamfer5-40-winding", "elephant-with-holes.off", 40, VS_METHOD_CHAMFER5, SignMode::kWinding},
    {"cycloidal-exact-40", "cycloidal.ply", 40, VS_METHOD_EXACT},
    {"cycloidal-edt-40", "cycloidal.ply", 40, VS_METHOD_EDT},
    {"cycloidal-chamfer-40", "cycloidal.ply", 40, VS_METHOD_CHAMFER},
    {"cycloidal-exact-40-nounion", "cycloidal.ply", 40, VS_METHOD_EXACT, SignMode::kFlood, UnionMode::kOff},
    {"cycloidal-exact-40-winding", "cycloidal.ply", 40, VS_METHOD_EXACT, SignMode::kWinding},
    {"pla-exact-64", "PLA_recycling_symbol.stl", 64, VS_METHOD_EXACT},
    {"pla-edt-64-union", "PLA_recycling_symbol.stl", 64, VS_METHOD_EDT, SignMode::kFlood, UnionMode::kOn},
    {"hinge-edt-48", "hinge.stl", 48, VS_METHOD_EDT},
    {"adis-chamfer-40", "ADIS16480.STL", 40, VS_METHOD_CHAMFER},
    {"twin-exact-40", "Generic_Twin_7081.1.t0_left.obj", 40, VS_METHOD_EXACT},
    {"engine-exact-40", "2CylinderEngine.glb", 40, VS_METHOD_EXACT},
};

void PrintTo(const VoxmapCase& c, std::ostream* os) {
  *os << c.name;
}

class VoxmapReference : public ::testing::TestWithParam<VoxmapCase> {};

TEST_P(VoxmapReference, BytesAsPinned) {
  const VoxmapCase& c = GetParam();
  const std::string path = resolve(c.mesh);
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found: " << kMeshDirHint;
  auto mesh = load_mesh(path);
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  VoxelizeOptions opt;
  opt.resolution = c.resolution;
  opt.method = c.method;
  opt.sign = c.sign;
  opt.union_mode = c.union_mode;
  opt.band_in = c.band_in;
  opt.band_out = c.band_out;
  auto map = voxelize(mesh.value(), opt);
  ASSERT_TRUE(map.ok()) << map.status().message();
  expect_reference(c.name, encode_voxmap(map.value(), c.encoding), VS_VXM_OFF_PAYLOAD_HASH,
                   VS_VXM_FIXED_HEADER, VS_VXM_OFF_PARAMS_SIZE);
}

// gtest names: the case's name with '-' and '.' as '_'.
std::string test_name(const char* name) {
  std::string n = name;
  for (char& ch : n)
    if (ch == '-' || ch == '.') ch = '_';
  return n;
}
std::string voxmap_case_name(const ::testing::TestParamInfo<VoxmapCase>& p) {
  return test_name(p.param.name);
}

INSTANTIATE_TEST_SUITE_P(Cases, VoxmapReference, ::testing::ValuesIn(kVoxmapCases), voxmap_case_name);

struct ShellCase {
  const char* name;
  const char* mesh;
  vs_sampling method;
  double spacing = 0;
  size_t points = 0;
  double density = 0, mass = 0;
  uint64_t seed = 1;
};

const ShellCase kShellCases[] = {
    {"spot-voxel-0.03", "examples/spot.obj", VS_SAMPLING_VOXEL, 0.03},
    {"spot-poisson-5000", "examples/spot.obj", VS_SAMPLING_POISSON, 0, 5000, 1000},
    {"fandisk-poisson-3000", "fandisk.off", VS_SAMPLING_POISSON, 0, 3000, 0, 2.0, 7},
    {"elephant-voxel-0.03", "elephant-with-holes.off", VS_SAMPLING_VOXEL, 0.03},
    {"lever-poisson-2000", "lever.stl", VS_SAMPLING_POISSON, 0, 2000, 7800},
    {"hinge-voxel-1.5", "hinge.stl", VS_SAMPLING_VOXEL, 1.5},
    {"pla-poisson-3000", "PLA_recycling_symbol.stl", VS_SAMPLING_POISSON, 0, 3000},
};

void PrintTo(const ShellCase& c, std::ostream* os) {
  *os << c.name;
}

class ShellReference : public ::testing::TestWithParam<ShellCase> {};

TEST_P(ShellReference, BytesAsPinned) {
  const ShellCase& c = GetParam();
  const std::string path = resolve(c.mesh);
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found: " << kMeshDirHint;
  auto mesh = load_mesh(path);
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  PointShellOptions opt;
  opt.method = c.method;
  opt.spacing = c.spacing;
  opt.points = c.points;
  opt.density = c.density;
  opt.mass = c.mass;
  opt.seed = c.seed;
  auto shell = build_point_shell(mesh.value(), opt);
  ASSERT_TRUE(shell.ok()) << shell.status().message();
  expect_reference(c.name, encode_pointshell(shell.value()), VS_VPS_OFF_PAYLOAD_HASH, VS_VPS_FIXED_HEADER,
                   VS_VPS_OFF_PARAMS_SIZE);
}

std::string shell_case_name(const ::testing::TestParamInfo<ShellCase>& p) {
  return test_name(p.param.name);
}

INSTANTIATE_TEST_SUITE_P(Cases, ShellReference, ::testing::ValuesIn(kShellCases), shell_case_name);

}  // namespace
}  // namespace voxshell::test

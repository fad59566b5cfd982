// voxshell's own mesh readers (formats/mesh_obj.cpp, mesh_stl.cpp, mesh_ply.cpp, mesh_off.cpp,
// mesh_gltf.cpp): OpenMesh's readers as an independent reference on every shared mesh, small files with known
// contents in every variant of each format, and one test per defect of issue 20's hostile-input report (each
// would pass a corrupt file, crash, allocate without bound or expand without bound if the reader were wrong).
#include <gtest/gtest.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>

#include "formats/atomic_file.h"
#include "formats/mesh.h"
#include "formats/mesh_builder.h"
#include "tests/openmesh_reader.h"
#include "tests/test_util.h"

namespace voxshell {
namespace {

StatusOr<TriangleMesh> parse(const std::string& bytes, const std::string& ext) {
  return parse_mesh(bytes, "/nonexistent/t." + ext, ext);
}

// The message of a file that must be refused, checked to name the file and to contain says.
void expect_refused(const std::string& bytes, const std::string& ext, const std::string& says) {
  auto m = parse(bytes, ext);
  ASSERT_FALSE(m.ok()) << ext << ": accepted; expected: " << says;
  EXPECT_NE(m.status().message().find("/nonexistent/t." + ext), std::string::npos) << m.status().message();
  EXPECT_NE(m.status().message().find(says), std::string::npos) << m.status().message();
}

template <class T>
void put(std::string& s, T v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  s.append(b, sizeof v);
}
template <class T>
void put_big(std::string& s, T v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  for (size_t i = 0; i < sizeof v / 2; ++i) std::swap(b[i], b[sizeof v - 1 - i]);
  s.append(b, sizeof v);
}

// A binary STL of one triangle per entry.
std::string binary_stl(const std::vector<std::array<float, 9>>& triangles) {
  std::string s(80, ' ');
  put(s, uint32_t(triangles.size()));
  for (const auto& t : triangles) {
    for (int i = 0; i < 3; ++i) put(s, 0.0f);
    for (float v : t) put(s, v);
    put(s, uint16_t(0));
  }
  return s;
}

std::string ascii_stl(const std::string& vertices) {
  return "solid t\nfacet normal 0 0 1\n outer loop\n" + vertices + " endloop\nendfacet\nendsolid t\n";
}

// The tetrahedron (0,0,0) (1,0,0) (0,1,0) (0,0,1), outward.
const char* kTetraObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

TEST(MeshReaders, AgreeWithOpenMeshOnEverySharedMesh) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  int compared = 0;
  for (const char* f :
       {"armadillo.off", "fandisk.off", "elephant-with-holes.off", "spot_triangulated.obj",
        "self_intersectA.obj", "Generic_Twin_7081.1.t0_left.obj", "lever.stl", "hinge.stl", "ADIS16480.STL",
        "PLA_recycling_symbol.stl", "UltimakerRobot_support.stl", "cycloidal.ply"}) {
    const std::string path = test::mesh_path(f);
    auto bytes = read_file_bytes(path);
    ASSERT_TRUE(bytes.ok()) << bytes.status().message();
    std::string ext = path.substr(path.find_last_of('.') + 1);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    auto ours = ext == "obj"   ? parse_obj(*bytes, path)
                : ext == "stl" ? parse_stl(*bytes, path)
                : ext == "ply" ? parse_ply(*bytes, path)
                               : parse_off(*bytes, path);
    ASSERT_TRUE(ours.ok()) << ours.status().message();
    auto reference = load_mesh_openmesh(path);
    ASSERT_TRUE(reference.ok()) << reference.status().message();
    // OpenMesh's STL reader merges equal positions itself; both, welded alike, list vertices in the order
    // of their first use.
    weld_identical_vertices(ours.value());
    weld_identical_vertices(reference.value());
    ASSERT_EQ(ours->triangles.size(), reference->triangles.size()) << f;
    ASSERT_EQ(ours->polygons_triangulated, reference->polygons_triangulated) << f;
    EXPECT_EQ(ours->triangles, reference->triangles) << f;
    // OpenMesh's readers parse text as float32: ours, in double, round to the same float (binary files
    // hold float32: equal).
    ASSERT_EQ(ours->vertices.size(), reference->vertices.size()) << f;
    size_t off_by_one = 0;
    for (size_t i = 0; i < ours->vertices.size(); ++i)
      for (int a = 0; a < 3; ++a) {
        const float o = float(ours->vertices[i][a]), r = float(reference->vertices[i][a]);
        if (o == r) continue;
        ASSERT_LE(std::fabs(o - r), std::fabs(std::nextafter(r, 2 * r + 1) - r)) << f << " vertex " << i;
        ++off_by_one;
      }
    EXPECT_LE(off_by_one, ours->vertices.size() / 1000) << f;  // a rare double rounding, no more
    ++compared;
  }
  EXPECT_EQ(compared, 12);
}

TEST(MeshReaders, ObjVariantsGiveTheirKnownMesh) {
  auto tetra = parse(kTetraObj, "obj");
  ASSERT_TRUE(tetra.ok()) << tetra.status().message();
  ASSERT_EQ(tetra->vertices.size(), 4u);
  ASSERT_EQ(tetra->triangles.size(), 4u);
  // Double precision from the text on: 0.1 is the double nearest to 0.1, not a float's.
  auto tenth = parse("v 0.1 0.2 0.3\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj");
  ASSERT_TRUE(tenth.ok());
  EXPECT_EQ(tenth->vertices[0].x, 0.1);
  EXPECT_EQ(tenth->vertices[0].z, 0.3);
  // v/vt/vn corners, negative (relative) indices, a quad fanned, a continuation line, comments, w and
  // colours, statements voxshell skips.
  auto variants = parse(
      "# a comment\nmtllib m.mtl\no thing\nv 0 0 0 1\nv 1 0 0 0.5 0.5 0.5\nvt 0 0\nvn 0 0 1\n"
      "v 1 1 0\nv 0 1 0\ng group\nusemtl red\ns off\nf 1/1/1 2/1/1 \\\n 3/1/1 4//1 # quad\n"
      "v 0 0 1\nf -5 -4 -1\nl 1 2\n",
      "obj");
  ASSERT_TRUE(variants.ok()) << variants.status().message();
  EXPECT_EQ(variants->vertices.size(), 5u);
  ASSERT_EQ(variants->triangles.size(), 3u);
  EXPECT_EQ(variants->polygons_triangulated, 1u);
  EXPECT_EQ(variants->triangles[1], (std::array<uint32_t, 3>{0, 2, 3}));
  EXPECT_EQ(variants->triangles[2], (std::array<uint32_t, 3>{0, 1, 4}));
}

TEST(MeshReaders, StlPlyOffVariantsGiveTheirKnownMesh) {
  // ASCII STL in capitals, two solids.
  auto two = parse(
      "SOLID a\nFACET NORMAL nan nan nan\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX 0 1 0\nENDLOOP\n"
      "ENDFACET\nENDSOLID a\nsolid b\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\n"
      "vertex 0 0 1e-3\nendloop\nendfacet\nendsolid b\n",
      "stl");
  ASSERT_TRUE(two.ok()) << two.status().message();
  EXPECT_EQ(two->triangles.size(), 2u);
  EXPECT_EQ(two->vertices.size(), 4u);  // welded
  // A binary STL whose header starts with "solid" (as many exporters write it).
  std::string b = binary_stl({{0, 0, 0, 1, 0, 0, 0, 1, 0}});
  b.replace(0, 5, "solid");
  auto binary = parse(b, "stl");
  ASSERT_TRUE(binary.ok()) << binary.status().message();
  EXPECT_EQ(binary->triangles.size(), 1u);
  // PLY: ASCII, and binary of both byte orders, with double coordinates, extra properties and elements, a
  // uchar/int list and a quad.
  const std::string ply_header =
      "element vertex 4\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\n"
      "element face 2\nproperty list uchar int vertex_indices\nproperty float quality\n"
      "element edge 1\nproperty list uchar uint vertex_index\nend_header\n";
  auto ascii = parse("ply\nformat ascii 1.0\ncomment c\n" + ply_header +
                         "0 0 0 1\n1 0 0 2\n1 1 0 3\n0.1 1 0 4\n4 0 1 2 3 0.5\n3 0 1 3 1\n2 0 1\n",
                     "ply");
  ASSERT_TRUE(ascii.ok()) << ascii.status().message();
  EXPECT_EQ(ascii->triangles.size(), 3u);
  EXPECT_EQ(ascii->polygons_triangulated, 1u);
  EXPECT_EQ(ascii->vertices[3].x, 0.1);
  for (bool big : {false, true}) {
    std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\n" + ply_header;
    auto d = [&](double v) { big ? put_big(s, v) : put(s, v); };
    auto i32 = [&](int32_t v) { big ? put_big(s, v) : put(s, v); };
    const double xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0.1, 1, 0}};
    for (const auto& v : xyz) d(v[0]), d(v[1]), d(v[2]), s += char(7);
    s += char(4), i32(0), i32(1), i32(2), i32(3), big ? put_big(s, 0.5f) : put(s, 0.5f);
    s += char(3), i32(0), i32(1), i32(3), big ? put_big(s, 1.0f) : put(s, 1.0f);
    s += char(2), i32(0), i32(1);
    auto m = parse(s, "ply");
    ASSERT_TRUE(m.ok()) << m.status().message();
    EXPECT_EQ(m->triangles, ascii->triangles) << big;
    EXPECT_EQ(m->vertices[3].x, 0.1) << big;
  }
  // OFF: counts on the keyword's line, comments, colours after positions and faces, COFF.
  auto off = parse("OFF 4 2 0\n# c\n0 0 0\n1 0 0 # c\n1 1 0\n0 1 0\n\n4 0 1 2 3 255 0 0\n3 0 1 3\n", "off");
  ASSERT_TRUE(off.ok()) << off.status().message();
  EXPECT_EQ(off->triangles.size(), 3u);
  auto coff = parse("COFF\n3 1 0\n0 0 0 1 0 0 1\n1 0 0 1 0 0 1\n0 1 0 1 0 0 1\n3 0 1 2\n", "off");
  ASSERT_TRUE(coff.ok()) << coff.status().message();
}

// Headers and comments longer than the 64 KiB the old pre-check read are no reason to refuse a file.
TEST(MeshReaders, LongHeadersAndCommentsAreRead) {
  const std::string comments(1 << 17, '#');
  std::string ply = "ply\nformat ascii 1.0\n";
  for (int i = 0; i < 5000; ++i) ply += "comment a comment line of some length, as scanners write them\n";
  ply +=
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  ASSERT_GT(ply.size(), 1u << 16);
  EXPECT_TRUE(parse(ply, "ply").ok());
  EXPECT_TRUE(parse("OFF\n" + comments + "\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "off").ok());
}

TEST(MeshReaders, StlDefectsAreRefused) {
  const float nan = std::nanf("");
  expect_refused(binary_stl({{0, 0, 0, 1, 0, 0, 0, nan, 0}}), "stl", "non-finite coordinate");
  expect_refused(binary_stl({{0, 0, 0, 1e38f, 0, 0, 0, 1, 0}}), "stl", "beyond the +-1e12");
  expect_refused(ascii_stl("vertex 0 0 0\nvertex nan 0 0\nvertex 0 1 0\n"), "stl", "non-finite");
  expect_refused(ascii_stl("vertex 0 0 0\nvertex abc 0 0\nvertex 0 1 0\n"), "stl", "but found 'abc'");
  expect_refused(ascii_stl("vertex 0 0 0\nvertex 1.0.0 0 0\nvertex 0 1 0\n"), "stl", "'1.0.0'");
  expect_refused(ascii_stl("vertex 0 0 0\nvertex 1e400 0 0\nvertex 0 1 0\n"), "stl", "out of range");
  expect_refused(ascii_stl("vertex 0 0 0\nvertex 1 0 0\n"), "stl", "a facet with 2 vertices");
  expect_refused(ascii_stl("vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\n"), "stl",
                 "more than 3 vertices");
  expect_refused(ascii_stl("vertex 0 0 0\nvertex 1 0 0\nvertex 0 1\n"), "stl", "the line ends");
  expect_refused("solid t\nfacet normal 0 0 1\n outer loop\nvertex 0 0 0\n", "stl", "ends inside a facet");
  expect_refused("solid t\n", "stl", "without 'endsolid'");
  std::string cut = binary_stl({{0, 0, 0, 1, 0, 0, 0, 1, 0}});
  cut.pop_back();
  expect_refused(cut, "stl", "declares 1 triangles");
}

TEST(MeshReaders, ObjDefectsAreRefused) {
  expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2147483648\n", "obj", "refers to vertex 2147483648");
  expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967297\n", "obj", "refers to vertex 4294967297");
  expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n", "obj", "out of range");
  expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "obj", "vertex 0");
  expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "obj", "refers to vertex");
  expect_refused("v 0 0 0\nv 1 0 0\nf 1 2\n", "obj", "a face with 2 corners");
  expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n", "obj", "'3x'");
  expect_refused("v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj", "non-finite");
  expect_refused("v 0 0 inf\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj", "non-finite");
  expect_refused("v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj", "the line ends");
  expect_refused("v 0 0 0 red\n", "obj", "'red'");
  expect_refused("v 0 0 +-1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj", "'+-1'");
  // A face refers to the vertices listed before it: a forward reference is refused, naming the line.
  expect_refused("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n", "obj", "line 3: a face refers to vertex 3");
}

TEST(MeshReaders, PlyAndOffDefectsAreRefusedBeforeAllocating) {
  const std::string vertices = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string ascii_face = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string ply = "ply\nformat ascii 1.0\n" + vertices;
  // A huge or negative count of corners, and a huge element count: refused on the count, at once.
  const auto start = std::chrono::steady_clock::now();
  expect_refused(ply +
                     "element face 1\nproperty list int int vertex_indices\nend_header\n0 0 0\n1 0 0\n"
                     "0 1 0\n2000000000 0 1 2\n",
                 "ply", "a list declares 2000000000 items");
  expect_refused(ply +
                     "element face 1\nproperty list int int vertex_indices\nend_header\n0 0 0\n1 0 0\n"
                     "0 1 0\n-5 0 1 2\n",
                 "ply", "a list declares -5 items");
  expect_refused(
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n",
      "ply", "declares 4000000000 'vertex' elements");
  expect_refused("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n", "off", "declares 2000000000 corners");
  expect_refused("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", "off", "declares -3 corners");
  expect_refused("OFF\n900000000 900000000 0\n0 0 0\n", "off", "declares 900000000 vertices");
  expect_refused("OFF\n-1 1 0\n", "off", "a negative count");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));  // not a timing: no loop ran
  // Counts that do not match the body: too few lines, and lines past the declared ones.
  expect_refused("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "off", "declares 2 faces");
  expect_refused("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n\n\n\n\n\n\n\n", "off",
                 "ends after 1 of the 2 faces");
  expect_refused("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n", "off", "its counts are wrong");
  expect_refused("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "off", "truncated");
  expect_refused("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n                  \n", "off",
                 "ends after 0 of the 1 faces");
  expect_refused(ply + ascii_face + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n", "ply",
                 "bytes follow the last");
  expect_refused(ply + ascii_face + "0 0 0\n1 0 0\n0 1 0\n", "ply", "truncated");
  // Corners that name no vertex, too few corners, bad numbers.
  expect_refused("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "off", "refers to vertex 3; the file has 3");
  expect_refused("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n# padding\n", "off", "a face with 2 corners");
  expect_refused("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0.0.1\n3 0 1 2\n", "off", "'0.0.1'");
  expect_refused(ply + ascii_face + "0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n", "ply", "refers to vertex -1");
  expect_refused(ply + ascii_face + "0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n", "ply", "non-finite");
  expect_refused("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n", "ply",
                 "without 'end_header'");
  expect_refused("ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nend_header\n0\n", "ply",
                 "no x, y and z");
  expect_refused("ply\nformat text 1.0\nend_header\n", "ply", "unknown PLY format");
  expect_refused("4OFF\n3 1 0\n", "off", "not supported");
  expect_refused("OFF BINARY\n", "off", "binary OFF is not supported");
  // Truncations of a valid binary PLY: refused at every cut, never read past the end.
  std::string s = "ply\nformat binary_little_endian 1.0\n" + vertices + ascii_face;
  for (int i = 0; i < 9; ++i) put(s, float(i % 2));
  s += char(3), put(s, int32_t(0)), put(s, int32_t(1)), put(s, int32_t(2));
  ASSERT_TRUE(parse(s, "ply").ok());
  for (size_t cut = s.find("end_header") + 11; cut < s.size(); ++cut)
    expect_refused(s.substr(0, cut), "ply", "truncated");
}

TEST(MeshReaders, EveryTextFormatRefusesHugeCoordinates) {
  expect_refused("v 0 0 1e38\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj", "beyond the +-1e12 mesh units");
  expect_refused("OFF\n3 1 0\n0 0 -3e12\n1 0 0\n0 1 0\n3 0 1 2\n", "off", "-3e+12");
  EXPECT_TRUE(parse("v 0 0 1e12\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj").ok());
}

// glTF: the JSON's nesting bounded, the node graph a forest, URIs confined, Draco ids checked.
TEST(MeshReaders, GltfDefectsAreRefused) {
  test::TempDir tmp;
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(tmp.file(name), std::ios::binary) << text;
    return tmp.file(name);
  };
  auto refused = [&](const std::string& path, const std::string& says) {
    auto m = load_mesh(path);
    ASSERT_FALSE(m.ok()) << path;
    EXPECT_NE(m.status().message().find(path), std::string::npos) << m.status().message();
    EXPECT_NE(m.status().message().find(says), std::string::npos) << m.status().message();
  };
  // One triangle in a data URI (36 bytes of float positions), instanced by the nodes given.
  auto model = [](const std::string& nodes, const std::string& scene, const std::string& uri) {
    std::string j = R"({"asset":{"version":"2.0"},"scenes":[{"nodes":)";
    j += scene;
    j += R"(}],"nodes":)";
    j += nodes;
    j += R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)";
    j += R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],)";
    j += R"("bufferViews":[{"buffer":0,"byteLength":36}],"buffers":[{"byteLength":36,"uri":")";
    j += uri;
    j += R"("}]})";
    return j;
  };
  const std::string data =
      "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";
  auto ok = load_mesh(write("ok.gltf", model(R"([{"mesh":0}])", "[0]", data)));
  ASSERT_TRUE(ok.ok()) << ok.status().message();
  EXPECT_EQ(ok->triangles.size(), 1u);
  // 20,000 nested arrays in extras (tinygltf would recurse through them).
  std::string deep = model(R"([{"mesh":0}])", "[0]", data);
  deep.insert(1, R"("extras":)" + std::string(20000, '[') + std::string(20000, ']') + ",");
  refused(write("deep.gltf", deep), "deeper than 64 levels");
  // A child listed twice; doubling at each of 40 levels would make 2^40 instances.
  std::string nodes = "[";
  for (int i = 0; i < 40; ++i)
    nodes += R"({"children":[)" + std::to_string(i + 1) + "," + std::to_string(i + 1) + "]},";
  nodes += R"({"mesh":0}])";
  const auto start = std::chrono::steady_clock::now();
  refused(write("dag.gltf", model(nodes, "[0]", data)), "reached twice");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));  // no expansion ran
  refused(write("cycle.gltf", model(R"([{"mesh":0,"children":[1]},{"children":[0]}])", "[0]", data)),
          "reached twice");
  refused(write("twice.gltf", model(R"([{"mesh":0}])", "[0,0]", data)), "reached twice");
  refused(write("nonode.gltf", model(R"([{"mesh":0}])", "[3]", data)), "node 3, which does not exist");
  // A long chain of nodes is read without recursion.
  std::string chain = "[";
  for (int i = 0; i < 100000; ++i) chain += R"({"children":[)" + std::to_string(i + 1) + "]},";
  chain += R"({"mesh":0}])";
  auto long_chain = load_mesh(write("chain.gltf", model(chain, "[0]", data)));
  EXPECT_TRUE(long_chain.ok()) << long_chain.status().message();
  // URIs: beside the file, fine; outside its folder (up, absolute, through a link), refused.
  std::string bin(36, '\0');
  const float one = 1;
  std::memcpy(&bin[12], &one, 4);
  std::memcpy(&bin[28], &one, 4);
  write("tri.bin", bin);
  EXPECT_TRUE(load_mesh(write("beside.gltf", model(R"([{"mesh":0}])", "[0]", "tri.bin"))).ok());
  std::filesystem::create_directory(tmp.file("sub"));
  refused(write("sub/up.gltf", model(R"([{"mesh":0}])", "[0]", "../tri.bin")),
          "outside the glTF file's folder");
  refused(write("abs.gltf", model(R"([{"mesh":0}])", "[0]", "/etc/passwd")),
          "not found");  // looked up beside the file
  std::filesystem::create_symlink("/etc/passwd", tmp.file("link.bin"));
  refused(write("link.gltf", model(R"([{"mesh":0}])", "[0]", "link.bin")), "outside");
  // ... unless the caller allows a wider folder.
  MeshReadOptions wider;
  wider.uri_root = tmp.path();
  EXPECT_TRUE(load_mesh(tmp.file("sub/up.gltf"), wider).ok());
  // The triangle cap counts instances.
  MeshReadOptions capped;
  capped.max_triangles = 2;
  EXPECT_TRUE(load_mesh(tmp.file("ok.gltf"), capped).ok());
  EXPECT_TRUE(
      load_mesh(write("three.gltf", model(R"([{"mesh":0},{"mesh":0},{"mesh":0}])", "[0,1,2]", data))).ok());
  auto three = load_mesh(tmp.file("three.gltf"), capped);
  ASSERT_FALSE(three.ok());
  EXPECT_NE(three.status().message().find("instances more than 2 triangles"), std::string::npos);
}

// KHR_draco_mesh_compression on the shared Draco glTF: an attribute id the Draco data lacks is an error,
// the real ids decode to the known triangle count.
TEST(MeshReaders, DracoAttributeIdsAreChecked) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  test::TempDir tmp;
  auto text = read_file_bytes(test::mesh_path("2CylinderEngine.gltf"));
  ASSERT_TRUE(text.ok());
  auto bin = read_file_bytes(test::mesh_path("2CylinderEngine.bin"));
  ASSERT_TRUE(bin.ok());
  ASSERT_TRUE(write_file_atomic(tmp.file("2CylinderEngine.bin"), bin->data(), bin->size()).ok());
  const size_t at = text->find("\"KHR_draco_mesh_compression\": {");  // a primitive's, not extensionsUsed
  ASSERT_NE(at, std::string::npos);
  const size_t pos = text->find("\"POSITION\"", at);
  ASSERT_NE(pos, std::string::npos);
  const size_t colon = text->find(':', pos), end = text->find_first_of(",}", colon);
  std::string bad = *text;
  bad.replace(colon + 1, end - colon - 1, "77");
  ASSERT_TRUE(write_file_atomic(tmp.file("bad.gltf"), bad.data(), bad.size()).ok());
  auto m = load_mesh(tmp.file("bad.gltf"));
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("Draco attribute 77 (POSITION) is not in"), std::string::npos)
      << m.status().message();
  ASSERT_TRUE(write_file_atomic(tmp.file("good.gltf"), text->data(), text->size()).ok());
  auto good = load_mesh(tmp.file("good.gltf"));
  ASSERT_TRUE(good.ok()) << good.status().message();
  EXPECT_EQ(good->triangles.size(), 110336u);
}

}  // namespace
}  // namespace voxshell

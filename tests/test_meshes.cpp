// The shared real meshes (../shared/data/meshes, see its SOURCES.md): every format loads, formats agree,
// holes are detected, degenerate faces give no NaN, extreme coordinates are stable, and the file formats
// round-trip.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <fstream>

#include "formats/atomic_file.h"
#include "formats/mesh.h"
#include "formats/vdb_file.h"
#include "formats/voxmap_file.h"
#include "test_util.h"
#include "voxelizer/fast_winding_number.h"
#include "voxelizer/voxelize.h"

namespace voxshell {
namespace {

using test::mesh_path;

struct Expected {
  const char* file;
  size_t triangles;
  Vec3 lo, hi;  // as SOURCES.md gives them (rounded)
};

const Expected kMeshes[] = {
    {"armadillo.off", 52000, {-63.5, -54.2, -57.7}, {63.5, 97.1, 57.7}},
    {"spot_triangulated.obj", 5856, {-0.472, -0.737, -0.669}, {0.472, 0.954, 1.049}},
    {"fandisk.off", 12946, {-0.460, -0.256, -0.5}, {0.460, 0.256, 0.5}},
    {"lever.stl", 774, {-163.1, -76.2, 0}, {24.9, 24.9, 42.3}},
    {"hinge.stl", 1212, {-0.18, -4.94, 0}, {49.8, 25.1, 10}},
    {"ADIS16480.STL", 7436, {-0.0224, -0.0061, -0.0192}, {0.0216, 0.0079, 0.0278}},
    {"PLA_recycling_symbol.stl", 1244, {169.5, 72.4, 0.5}, {192.5, 102.0, 0.9}},
    {"cycloidal.ply", 43368, {0.240, -0.339, 0.811}, {2.115, 1.536, 1.918}},
    {"elephant-with-holes.off", 4463, {-0.360, -0.5, -0.302}, {0.360, 0.5, 0.302}},
    {"self_intersectA.obj", 17160, {-0.981, -0.119, -0.125}, {0.659, 0.856, 1.866}},
    {"Generic_Twin_7081.1.t0_left.obj", 19704, {-23920, 1855, 4389}, {-15670, 16580, 6234}},
    {"2CylinderEngine.glb", 121496, {-371.7, -181.0, -140.0}, {371.7, 92.0, 128.0}},
    {"2CylinderEngine.gltf", 110336, {-371.7, -181.0, -140.0}, {371.7, 92.0, 128.0}},
    {"UltimakerRobot_support.stl", 187974, {-12.95, -7.5, 0}, {12.95, 7.5, 33.8}},
};

TEST(SharedMeshes, EveryFileLoadsWithItsTrianglesAndBounds) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  for (const Expected& e : kMeshes) {
    auto m = load_mesh(mesh_path(e.file));
    ASSERT_TRUE(m.ok()) << m.status().message();
    EXPECT_EQ(m->triangles.size(), e.triangles) << e.file;
    const Vec3 lo = m->bbox_min(), hi = m->bbox_max();
    const double ext = norm(e.hi - e.lo);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(lo[a], e.lo[a], 2e-3 * ext + 1e-4) << e.file;
      EXPECT_NEAR(hi[a], e.hi[a], 2e-3 * ext + 1e-4) << e.file;
    }
    EXPECT_NE(m->source_hash, 0u);
  }
}

VoxmapData voxelize_ok(const TriangleMesh& mesh, VoxelizeOptions opt, VoxelizeReport* rep = nullptr) {
  auto r = voxelize(mesh, opt, rep);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return r.ok() ? std::move(r).value() : VoxmapData{};
}

TEST(SharedMeshes, TheSameMeshInTwoFormatsGivesTheSameVoxmap) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  test::TempDir tmp;
  auto off = load_mesh(mesh_path("armadillo.off"));
  ASSERT_TRUE(off.ok());
  ASSERT_TRUE(write_mesh_obj(off.value(), tmp.file("a.obj")).ok());
  auto obj = load_mesh(tmp.file("a.obj"));
  ASSERT_TRUE(obj.ok()) << obj.status().message();
  VoxelizeOptions opt;
  opt.resolution = 48;
  const VoxmapData a = voxelize_ok(off.value(), opt), b = voxelize_ok(obj.value(), opt);
  ASSERT_EQ(a.values.size(), b.values.size());
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.classes, b.classes);
}

// On a closed mesh the flood fill cannot leak, so the winding-number check is skipped (and its tree not
// built). The claim is checked here against the winding number itself: no voxel that the flood fill calls
// exterior is inside by winding number.
TEST(SharedMeshes, ClosedMeshesGiveNoLeakWarning) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  for (const char* f : {"armadillo.off", "spot_triangulated.obj", "fandisk.off", "lever.stl", "hinge.stl"}) {
    auto m = load_mesh(mesh_path(f));
    ASSERT_TRUE(m.ok());
    VoxelizeOptions opt;
    opt.resolution = 40;
    VoxelizeReport rep;
    const VoxmapData flood = voxelize_ok(m.value(), opt, &rep);
    EXPECT_TRUE(rep.warnings.empty()) << f << ": " << (rep.warnings.empty() ? "" : rep.warnings[0].message);
    EXPECT_GT(rep.counts[2], 0u) << f;
    EXPECT_TRUE(rep.leak_check_skipped) << f;
    EXPECT_EQ(rep.leak_samples, 0u) << f;
    opt.sign = SignMode::kWinding;
    const VoxmapData wind = voxelize_ok(m.value(), opt);
    ASSERT_EQ(flood.count(), wind.count());
    size_t leaked = 0, interior = 0;
    for (size_t v = 0; v < flood.count(); ++v) {
      leaked += flood.classes[v] == VS_VOXEL_EXTERIOR && wind.classes[v] == VS_VOXEL_INTERIOR;
      interior += wind.classes[v] == VS_VOXEL_INTERIOR;
    }
    EXPECT_GT(interior, 100u) << f;
    EXPECT_EQ(leaked, 0u) << f;
  }
}

TEST(SharedMeshes, HolesAreDetectedAndWindingSignClassifiesThem) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  auto m = load_mesh(mesh_path("elephant-with-holes.off"));
  ASSERT_TRUE(m.ok());
  VoxelizeOptions opt;
  opt.resolution = 64;
  VoxelizeReport flood_rep;
  voxelize_ok(m.value(), opt, &flood_rep);
  const Warning* leak = find_warning(flood_rep.warnings, WarningCode::kFloodFillLeak);
  ASSERT_NE(leak, nullptr);
  EXPECT_EQ(leak->count, flood_rep.leak_mismatches);
  EXPECT_EQ(leak->total, flood_rep.leak_samples);
  EXPECT_GT(leak->count * 500, leak->total);  // the warning's threshold

  opt.sign = SignMode::kWinding;
  VoxelizeReport rep;
  const VoxmapData w = voxelize_ok(m.value(), opt, &rep);
  // Against the exact generalized winding number: every voxel clearly inside or outside is classified right.
  const FastWindingNumber exact(m->vertices, m->triangles);
  size_t checked = 0, wrong = 0, inside = 0;
  // Across the elephant's large holes its interior has w of 0.75 to 0.95 only.
  for (size_t v = 0; v < w.count(); v += 11) {
    if (w.classes[v] == VS_VOXEL_SURFACE) continue;
    const uint32_t i = uint32_t(v % w.dims[0]), j = uint32_t((v / w.dims[0]) % w.dims[1]),
                   k = uint32_t(v / (size_t(w.dims[0]) * w.dims[1]));
    const double wn = exact.exact(w.origin + Vec3{i + 0.5, j + 0.5, k + 0.5} * w.voxel_size);
    if (wn > 0.25 && wn < 0.75) continue;
    ++checked;
    inside += wn >= 0.75;
    wrong += (w.classes[v] == VS_VOXEL_INTERIOR) != (wn >= 0.75);
    if (wn >= 0.75) {
      EXPECT_GT(w.values[v], 0);
    }
  }
  EXPECT_GT(inside, 100u);
  EXPECT_EQ(wrong, 0u) << "of " << checked;
}

// A Draco-compressed primitive whose references point nowhere (tinygltf decodes it before checking them; the
// fuzzer found the first of these reading out of bounds): each a clear error naming the file, never a crash.
TEST(SharedMeshes, DracoReferencesOutOfRangeAreErrors) {
  test::TempDir tmp;
  // The glTF's JSON from its parts, appended (GCC 12 warns falsely about `"literal" + std::string`).
  auto gltf = [](const char* bv, const char* idx, const char* rest) {
    std::string j = R"({"asset":{"version":"2.0"},"extensionsUsed":["KHR_draco_mesh_compression"],)";
    j += R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":)";
    j += idx;
    j += R"(,"extensions":{"KHR_draco_mesh_compression":{"bufferView":)";
    j += bv;
    j +=
        R"(,"attributes":{"POSITION":0}}}}]}],"accessors":[{"componentType":5126,"count":3,"type":"VEC3"}],)";
    j += rest;
    j += "}";
    return j;
  };
  const char* buffer =
      R"("buffers":[{"byteLength":4,"uri":"data:application/octet-stream;base64,AAAAAA=="}],)";
  const struct {
    std::string json;
    const char* says;
  } cases[] = {
      {gltf("0", "0", R"("bufferViews":[{"buffer":0,"byteLength":8}])"), "buffer that does not exist"},
      {gltf("3", "0", R"("bufferViews":[])"), "bufferView that does not exist"},
      {gltf("0", "0",
            (std::string(buffer) + R"("bufferViews":[{"buffer":0,"byteOffset":2,"byteLength":8}])").c_str()),
       "outside its buffer"},
      {gltf("0", "7", (std::string(buffer) + R"("bufferViews":[{"buffer":0,"byteLength":4}])").c_str()),
       "indices accessor"},
  };
  int n = 0;
  for (const auto& c : cases) {
    const std::string path = tmp.file("bad" + std::to_string(n++) + ".gltf");
    std::ofstream(path) << c.json;
    auto m = load_mesh(path);
    ASSERT_FALSE(m.ok()) << c.says;
    EXPECT_NE(m.status().message().find(c.says), std::string::npos) << m.status().message();
    EXPECT_NE(m.status().message().find(path), std::string::npos) << m.status().message();
  }
}

// Not run under ASan + UBSan (scripts/test): 45 s there, for what the Release run already holds.
TEST(SharedMeshes, DegenerateTrianglesGiveNoNaN) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  for (const char* f : {"2CylinderEngine.glb", "2CylinderEngine.gltf"}) {
    auto m = load_mesh(mesh_path(f));
    ASSERT_TRUE(m.ok());
    for (vs_method method : {VS_METHOD_EXACT, VS_METHOD_EDT}) {
      VoxelizeOptions opt;
      opt.resolution = 64;
      opt.method = method;
      VoxelizeReport rep;
      const VoxmapData v = voxelize_ok(m.value(), opt, &rep);
      for (float x : v.values) ASSERT_TRUE(std::isfinite(x)) << f;
      EXPECT_GT(rep.counts[2], 0u);
    }
  }
}

// An assembly's union boundary is cut into pieces by whichever threads are free; the voxmap must not depend
// on them (the EDT takes its triangles from the pieces, so their order once decided equidistant ties).
TEST(SharedMeshes, AssemblyVoxmapsDoNotDependOnThreads) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  auto m = load_mesh(mesh_path("cycloidal.ply"));
  ASSERT_TRUE(m.ok());
  VoxelizeOptions opt;
  opt.resolution = 32;
  opt.method = VS_METHOD_EDT;
  VoxmapData one, many;
  tbb::task_arena(1).execute([&] { one = voxelize_ok(m.value(), opt, nullptr); });
  tbb::task_arena(4).execute([&] { many = voxelize_ok(m.value(), opt, nullptr); });
  EXPECT_EQ(one.values, many.values);
}

// Grid-local coordinates: a mesh far from the origin, or at a tiny scale, voxelizes like its centered or
// rescaled copy.
TEST(SharedMeshes, HugeOffsetsAndTinyScalesAreStable) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  auto twin = load_mesh(mesh_path("Generic_Twin_7081.1.t0_left.obj"));
  ASSERT_TRUE(twin.ok());
  // Positions rounded to float, so that moving them by the (double) center below is exact: the two meshes
  // are then the same shape, bit for bit.
  for (auto& p : twin->vertices) p = {double(float(p.x)), double(float(p.y)), double(float(p.z))};
  TriangleMesh centered = twin.value();
  const Vec3 mid = (centered.bbox_min() + centered.bbox_max()) * 0.5;
  for (auto& p : centered.vertices) p = p - mid;
  VoxelizeOptions opt;
  opt.resolution = 48;
  const VoxmapData a = voxelize_ok(twin.value(), opt), b = voxelize_ok(centered, opt);
  ASSERT_EQ(a.values.size(), b.values.size());
  EXPECT_EQ(a.classes, b.classes);
  for (size_t v = 0; v < a.count(); ++v) ASSERT_NEAR(a.values[v], b.values[v], 1e-6 * a.voxel_size);

  auto adis = load_mesh(mesh_path("ADIS16480.STL"));
  ASSERT_TRUE(adis.ok());
  TriangleMesh big = adis.value();
  for (auto& p : big.vertices) p = p * 1024.0;  // a power of two: the scaled copy is exact
  const VoxmapData s = voxelize_ok(adis.value(), opt), l = voxelize_ok(big, opt);
  EXPECT_EQ(s.classes, l.classes);
  for (size_t v = 0; v < s.count(); ++v)
    ASSERT_NEAR(double(s.values[v]) * 1024.0, l.values[v], 1e-6 * l.voxel_size);
}

TEST(SharedMeshes, VxmAndVdbRoundTrips) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  test::TempDir tmp;
  auto m = load_mesh(mesh_path("spot_triangulated.obj"));
  ASSERT_TRUE(m.ok());
  VoxelizeOptions opt;
  opt.resolution = 40;
  opt.band_out = 2;
  const VoxmapData v = voxelize_ok(m.value(), opt);
  ASSERT_TRUE(write_voxmap(v, VS_ENCODING_F32, tmp.file("s.vxm")).ok());
  auto back = read_voxmap(tmp.file("s.vxm"));
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->values, v.values);
  EXPECT_EQ(back->classes, v.classes);
  EXPECT_EQ(back->source_hash, m->source_hash);
  EXPECT_EQ(back->voxel_size, v.voxel_size);

  ASSERT_TRUE(write_vdb(v, tmp.file("s.vdb")).ok());
  auto vdb = read_vdb(tmp.file("s.vdb"), v.dims);
  ASSERT_TRUE(vdb.ok()) << vdb.status().message();
  EXPECT_NEAR(vdb->voxel_size, v.voxel_size, 1e-12 * v.voxel_size);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(vdb->origin[a], v.origin[a], 1e-9);
  // OpenVDB stores minus our values; inactive (far exterior) voxels read as its background, -band_out voxels
  // here.
  for (size_t i = 0; i < v.count(); ++i) ASSERT_FLOAT_EQ(vdb->values[i], v.values[i]) << i;
}

TEST(SharedMeshes, CorruptFilesGiveErrorsNotCrashes) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  test::TempDir tmp;
  const char* sources[] = {"lever.stl",     "hinge.stl",           "spot_triangulated.obj", "fandisk.off",
                           "cycloidal.ply", "2CylinderEngine.glb", "2CylinderEngine.gltf"};
  for (const char* f : sources) {
    auto bytes = read_file_bytes(mesh_path(f));
    ASSERT_TRUE(bytes.ok());
    const std::string ext = std::string(f).substr(std::string(f).find_last_of('.'));
    for (size_t cut : {size_t(0), size_t(1), size_t(40), bytes->size() / 3, bytes->size() - 7}) {
      const std::string path = tmp.file("cut" + std::to_string(cut) + ext);
      ASSERT_TRUE(write_file_atomic(path, bytes->data(), std::min(cut, bytes->size())).ok());
      auto m = load_mesh(path);
      if (!m.ok()) {
        EXPECT_NE(m.status().message().find(path), std::string::npos) << m.status().message();
      } else {
        for (const auto& t : m->triangles)
          for (uint32_t i : t) ASSERT_LT(i, m->vertices.size());
      }
    }
  }
  auto missing = load_mesh(tmp.file("nope.obj"));
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("nope.obj"), std::string::npos);
  auto unknown = load_mesh(mesh_path("SOURCES.md"));
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("unknown mesh format"), std::string::npos);
}

}  // namespace
}  // namespace voxshell

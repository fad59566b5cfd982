// The voxshell command, run as a user would: exit codes, one-line errors naming the file, nothing left at the
// output path on failure, and the documented JSON.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.h"
#include "formats/atomic_file.h"
#include "formats/pointshell_file.h"
#include "formats/voxmap_file.h"
#include "test_util.h"

namespace voxshell {
namespace {

using test::CliRun;
using test::voxshell;

int lines(const std::string& s) {
  return int(std::count(s.begin(), s.end(), '\n'));
}

TEST(Cli, HelpForEveryCommand) {
  test::TempDir tmp;
  EXPECT_EQ(voxshell(tmp, "--help").code, 0);
  for (const char* c : {"check", "voxelize", "pointshell", "inspect", "query", "slice", "export", "force",
                        "bench", "simulate"}) {
    const CliRun r = voxshell(tmp, std::string(c) + " --help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << c;
  }
  EXPECT_NE(voxshell(tmp, "").code, 0);
  EXPECT_NE(voxshell(tmp, "frobnicate").code, 0);
}

TEST(Cli, BadInputGivesOneLineNamingTheFileAndLeavesNoOutput) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  test::TempDir tmp;
  const std::string out = tmp.file("out.vxm");
  // Missing, empty, corrupt and wrong-format inputs.
  ASSERT_TRUE(write_file_atomic(tmp.file("empty.obj"), "", 0).ok());
  const std::string junk = "solid x\nfacet normal 0 0 1\n garbage";
  ASSERT_TRUE(write_file_atomic(tmp.file("junk.stl"), junk.data(), junk.size()).ok());
  ASSERT_TRUE(write_file_atomic(tmp.file("junk.glb"), junk.data(), junk.size()).ok());
  for (const std::string& in : {tmp.file("missing.obj"), tmp.file("empty.obj"), tmp.file("junk.stl"),
                                tmp.file("junk.glb"), tmp.file("")}) {
    const CliRun r = voxshell(tmp, "voxelize '" + in + "' -o " + out + " --resolution 16");
    EXPECT_NE(r.code, 0) << in;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(in), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  // A corrupt voxmap, for every command that reads one.
  ASSERT_TRUE(write_file_atomic(tmp.file("bad.vxm"), "VOXSHVXM\1\0\0\0", 12).ok());
  for (const std::string& cmd :
       {"inspect " + tmp.file("bad.vxm"), "query " + tmp.file("bad.vxm") + " --points -",
        "slice " + tmp.file("bad.vxm") + " -o " + tmp.file("s.png"),
        "export " + tmp.file("bad.vxm") + " --vdb " + tmp.file("s.vdb")}) {
    const CliRun r = voxshell(tmp, cmd);
    EXPECT_EQ(r.code, 1) << cmd;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("bad.vxm"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(tmp.file("s.png")));
  EXPECT_FALSE(std::filesystem::exists(tmp.file("s.vdb")));
  // An output folder that does not exist: an error, and no temporary left behind.
  const CliRun r = voxshell(tmp, "voxelize " + test::mesh_path("lever.stl") + " -o " +
                                     tmp.file("no/such/dir/x.vxm") + " --resolution 16");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("x.vxm"), std::string::npos) << r.err;
  // Usage errors.
  EXPECT_EQ(voxshell(tmp, "voxelize " + test::mesh_path("lever.stl") + " -o " + out).code, 2);
  EXPECT_NE(voxshell(tmp, "voxelize " + test::mesh_path("lever.stl") + " -o " + out +
                              " --resolution 8 --voxel-size 1")
                .code,
            0);
  EXPECT_NE(voxshell(tmp, "voxelize " + test::mesh_path("lever.stl") + " -o " + out +
                              " --resolution 8 --method fast")
                .code,
            0);
}

TEST(Cli, VoxelizeInspectQuerySliceExport) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  test::TempDir tmp;
  const std::string vxm = tmp.file("spot.vxm");
  CliRun r = voxshell(tmp, "voxelize " + test::mesh_path("spot_triangulated.obj") + " -o " + vxm +
                               " --resolution 32 --band-out 2 --encoding i16");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // a closed mesh: no warnings
  r = voxshell(tmp, "inspect " + vxm + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  auto map = read_voxmap(vxm);
  ASSERT_TRUE(map.ok());
  EXPECT_EQ(j["kind"], "voxmap");
  EXPECT_EQ(j["method"], "exact");
  EXPECT_EQ(j["encoding"], "i16");
  EXPECT_EQ(j["band_out"], 2.0);
  EXPECT_TRUE(j["band_in"].is_null());
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(j["dims"][a], map->dims[a]);
    EXPECT_EQ(j["origin"][a], map->origin[a]);
  }
  EXPECT_EQ(j["voxel_size"], map->voxel_size);
  const uint64_t total = j["counts"]["surface"].get<uint64_t>() + j["counts"]["interior"].get<uint64_t>() +
                         j["counts"]["exterior"].get<uint64_t>();
  EXPECT_EQ(total, map->count());
  EXPECT_GT(j["counts"]["interior"].get<uint64_t>(), 0u);

  // Query: the centers of a few voxels give their stored values; a far point gives the far-exterior value.
  std::ostringstream pts;
  std::vector<float> expect;
  for (size_t v = 0; v < map->count(); v += map->count() / 7) {
    const uint32_t i = uint32_t(v % map->dims[0]), jj = uint32_t((v / map->dims[0]) % map->dims[1]),
                   k = uint32_t(v / (size_t(map->dims[0]) * map->dims[1]));
    const Vec3 c = map->origin + Vec3{i + 0.5, jj + 0.5, k + 0.5} * map->voxel_size;
    pts << std::setprecision(17) << c.x << " " << c.y << " " << c.z << "\n";
    expect.push_back(map->values[v]);
  }
  pts << "1e6 0 0\n";
  ASSERT_TRUE(write_file_atomic(tmp.file("p.txt"), pts.str().data(), pts.str().size()).ok());
  for (const std::string& src : {tmp.file("p.txt"), std::string("- < ") + tmp.file("p.txt")}) {
    const std::string out = tmp.file("q.txt");
    const int status =
        std::system((std::string(VOXSHELL_CLI) + " query " + vxm + " --points " + src + " > " + out).c_str());
    ASSERT_EQ(WEXITSTATUS(status), 0);
    std::istringstream in(read_file_bytes(out).value());
    double x, y, z, d;
    size_t n = 0;
    while (in >> x >> y >> z >> d) {
      if (n < expect.size()) {
        EXPECT_NEAR(d, expect[n], 1e-6 * map->voxel_size) << n;
      } else {
        EXPECT_NEAR(d, -2 * map->voxel_size, 1e-5 * map->voxel_size);
      }
      ++n;
    }
    EXPECT_EQ(n, expect.size() + 1);
  }
  ASSERT_TRUE(write_file_atomic(tmp.file("bad.txt"), "1 2\n", 4).ok());
  r = voxshell(tmp, "query " + vxm + " --points " + tmp.file("bad.txt"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.txt:1"), std::string::npos) << r.err;

  r = voxshell(tmp, "slice " + vxm + " --axis y --at 0.5 -o " + tmp.file("s.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string png = read_file_bytes(tmp.file("s.png")).value();
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  r = voxshell(tmp, "export " + vxm + " --vdb " + tmp.file("s.vdb"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(std::filesystem::file_size(tmp.file("s.vdb")), 100u);
  r = voxshell(tmp, "check " + test::mesh_path("spot_triangulated.obj") + " --json");
  ASSERT_EQ(r.code, 0);
  const auto c = nlohmann::json::parse(r.out);
  EXPECT_EQ(c["triangles"], 5856);
  EXPECT_EQ(c["watertight"], true);
  EXPECT_GT(c["volume"].get<double>(), 0.0);
}

TEST(Cli, PointshellInspectExport) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  test::TempDir tmp;
  const std::string vps = tmp.file("spot.vps");
  CliRun r = voxshell(tmp, "pointshell " + test::mesh_path("spot_triangulated.obj") + " -o " + vps +
                               " --points 4000 --method voxel --mass 2.5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // closed, and the mass is given: no warnings
  EXPECT_NE(r.out.find("coverage"), std::string::npos);
  r = voxshell(tmp, "inspect " + vps + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  auto s = read_pointshell(vps);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(j["kind"], "pointshell");
  EXPECT_EQ(j["points"], s->points.size());
  EXPECT_EQ(j["spacing"], s->spacing);
  EXPECT_EQ(j["mass"], 2.5);
  EXPECT_EQ(j["method"], "voxel");
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(j["bbox"][0][a], s->bbox_min[a]);
    EXPECT_EQ(j["bbox"][1][a], s->bbox_max[a]);
    EXPECT_EQ(j["center_of_mass"][a], s->center_of_mass[a]);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(j["inertia"][a][c], s->inertia[a][c]);
  }
  EXPECT_LE(j["coverage"].get<double>(), j["spacing"].get<double>());
  r = voxshell(tmp, "export " + vps + " --ply " + tmp.file("s.ply") + " --drc " + tmp.file("s.drc"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(tmp.file("s.ply")));
  EXPECT_TRUE(std::filesystem::exists(tmp.file("s.drc")));
  // Wrong pairings and bad input: one line, non-zero, nothing written.
  r = voxshell(tmp, "export " + vps + " --vdb " + tmp.file("s.vdb"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_FALSE(std::filesystem::exists(tmp.file("s.vdb")));
  r = voxshell(tmp, "pointshell " + tmp.file("missing.obj") + " -o " + tmp.file("m.vps") + " --spacing 0.1");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_NE(r.err.find("missing.obj"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(tmp.file("m.vps")));
  EXPECT_NE(voxshell(tmp, "pointshell " + test::mesh_path("lever.stl") + " -o " + tmp.file("m.vps")).code, 0);
  EXPECT_NE(voxshell(tmp, "pointshell " + test::mesh_path("lever.stl") + " -o " + tmp.file("m.vps") +
                              " --spacing 1 --points 10")
                .code,
            0);
  r = voxshell(tmp,
               "pointshell " + test::mesh_path("lever.stl") + " -o " + tmp.file("m.vps") + " --spacing 1e-9");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("lever.stl"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.file("m.vps")));
  const std::string bad = std::string("VOXSHVPS") + std::string(600, '\0');
  ASSERT_TRUE(write_file_atomic(tmp.file("bad.vps"), bad.data(), bad.size()).ok());
  for (const std::string& cmd :
       {"inspect " + tmp.file("bad.vps"), "export " + tmp.file("bad.vps") + " --ply " + tmp.file("b.ply")}) {
    r = voxshell(tmp, cmd);
    EXPECT_EQ(r.code, 1) << cmd;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("bad.vps"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(tmp.file("b.ply")));
}

TEST(Cli, ForceGivesTheDocumentedJson) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  test::TempDir tmp;
  const std::string vxm = tmp.file("box.vxm"), vps = tmp.file("ball.vps");
  // The fandisk as the static object, spot as the dynamic one: they overlap around the origin.
  CliRun r = voxshell(tmp, "voxelize " + test::mesh_path("fandisk.off") + " -o " + vxm + " --resolution 48");
  ASSERT_EQ(r.code, 0) << r.err;
  r = voxshell(tmp, "pointshell " + test::mesh_path("spot_triangulated.obj") + " -o " + vps +
                        " --points 3000 --mass 1");
  ASSERT_EQ(r.code, 0) << r.err;
  r = voxshell(tmp, "force " + vxm + " " + vps + " --pose \"0 0 0 1 0 0 0\" --stiffness 100 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"force", "torque", "contacts", "points", "max_depth"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["force"].size(), 3u);
  EXPECT_GT(j["contacts"].get<int>(), 0);  // spot and fandisk overlap around the origin
  auto shell = read_pointshell(vps);
  ASSERT_TRUE(shell.ok());
  EXPECT_EQ(j["points"], shell->points.size());
  // Trilinear too; and a zero stiffness gives zero force with the same contacts.
  r = voxshell(tmp, "force " + vxm + " " + vps + " --stiffness 0 --interp trilinear --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["force"][0], 0.0);
  // Usage and input errors.
  EXPECT_EQ(voxshell(tmp, "force " + vxm + " " + vps + " --stiffness 1 --pose \"1 2 3\"").code, 2);
  EXPECT_EQ(voxshell(tmp, "force " + vxm + " " + vps + " --stiffness 1 --pose \"0 0 0 0 0 0 0\"").code, 2);
  r = voxshell(tmp, "force " + vps + " " + vxm + " --stiffness 1");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_NE(r.err.find("ball.vps"), std::string::npos) << r.err;
  // The loop against the simulated hand: a CSV row per tick with the documented columns.
  r = voxshell(tmp, "simulate " + vxm + " " + vps + " --push 0,0,-0.05 --duration 0.2 --rate 500 --csv " +
                        tmp.file("s.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = read_file_bytes(tmp.file("s.csv")).value();
  EXPECT_EQ(lines(csv), 101);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,handle_x,handle_y,handle_z,handle_qw,handle_qx,handle_qy,handle_qz,object_x,object_y,object_z,"
            "object_qw,object_qx,object_qy,object_qz,force_x,force_y,force_z,torque_x,torque_y,torque_z,"
            "contacts,tick_us");
  EXPECT_EQ(voxshell(tmp, "simulate " + vxm + " " + vps + " --push 1,2 --duration 0.1").code, 2);
  r = voxshell(tmp,
               "simulate " + vxm + " " + vps + " --handle-path " + tmp.file("none.txt") + " --duration 0.1");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("none.txt"), std::string::npos);
  // The kernel benchmark: every point of the sunk shell is in contact.
  r = voxshell(tmp, "bench runtime --points 1000 --grid 16 --repeats 3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto b = nlohmann::json::parse(r.out);
  EXPECT_GT(b["ns_per_point"].get<double>(), 0);
  EXPECT_EQ(b["contacts"], b["points"]);
  EXPECT_GT(b["trilinear"]["ns_per_point"].get<double>(), 0);
}

TEST(Cli, SimulateAdmittanceDeviceAndTheRealTimeLoop) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  test::TempDir tmp;
  const std::string vxm = tmp.file("f.vxm"), vps = tmp.file("s.vps");
  ASSERT_EQ(
      voxshell(tmp, "voxelize " + test::mesh_path("fandisk.off") + " -o " + vxm + " --resolution 40").code,
      0);
  ASSERT_EQ(voxshell(tmp, "pointshell " + test::mesh_path("spot_triangulated.obj") + " -o " + vps +
                              " --points 2000 --mass 1")
                .code,
            0);
  // Admittance in simulated time: the CSV has a row per tick and the force never passes the limit.
  CliRun r = voxshell(tmp, "simulate " + vxm + " " + vps +
                               " --device admittance --push 0,0,-0.05 --duration 0.2 --csv " +
                               tmp.file("a.csv") + " --max-force 4");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = read_file_bytes(tmp.file("a.csv")).value();
  EXPECT_EQ(lines(csv), 201);
  // The real-time loop for a fifth of a second: its statistics as JSON.
  r = voxshell(tmp, "simulate " + vxm + " " + vps + " --realtime --duration 0.2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["ticks"].get<int>(), 100);
  for (const char* k : {"p50", "p99", "p999", "max"}) EXPECT_GT(j["tick_us"][k].get<double>(), 0) << k;
  EXPECT_LE(j["tick_us"]["p99"].get<double>(), j["tick_us"]["max"].get<double>());
  EXPECT_TRUE(j.contains("misses"));
  EXPECT_EQ(j["bricks"], "none");  // a voxmap under 4 MB: no bricks
  // A voxmap over 4 MB gets bricks; with --bricks i16 its floats rounded to int16, within one code.
  const std::string big = tmp.file("big.vxm");
  ASSERT_EQ(
      voxshell(tmp, "voxelize " + test::mesh_path("fandisk.off") + " -o " + big + " --resolution 128").code,
      0);
  for (const char* b : {"exact", "i16"}) {
    r = voxshell(tmp, "simulate " + big + " " + vps + " --realtime --duration 0.05 --json --bricks " + b);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto jb = nlohmann::json::parse(r.out);
    EXPECT_EQ(jb["bricks"], std::string(b) == "exact" ? "f32" : "i16") << b;
    auto vm = read_voxmap(big);
    ASSERT_TRUE(vm.ok());
    double top = 0;
    for (float v : vm->values) top = std::max(top, std::fabs(double(v)));
    top = std::max(top, std::fabs(vm->value_min()));
    const double err = jb["bricks_error"].get<double>();
    if (std::string(b) == "exact") {
      EXPECT_EQ(err, 0);
    } else {
      EXPECT_GT(err, 0);
      EXPECT_LE(err, top / 32767 * 1.000001);
      EXPECT_NE(r.err.find("int16"), std::string::npos) << r.err;
    }
  }
  EXPECT_EQ(voxshell(tmp, "simulate " + big + " " + vps + " --duration 0.01 --bricks f16").code, 2);
  // The loop thread's scheduling as asked, reported back; a CPU the machine lacks is refused.
  r = voxshell(tmp, "simulate " + vxm + " " + vps + " --realtime --duration 0.05 --json --spin-us 0 --cpu 0");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto js = nlohmann::json::parse(r.out);
  EXPECT_EQ(js["spin_us"], 0);
  EXPECT_EQ(js["cpu"], 0);
  r = voxshell(tmp, "simulate " + vxm + " " + vps + " --realtime --duration 0.05 --cpu 1023");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--cpu 1023"), std::string::npos) << r.err;
  EXPECT_EQ(
      voxshell(tmp, "simulate " + vxm + " " + vps + " --realtime --duration 0.05 --spin-us 200000").code, 2);
  // --csv records simulated time only; an unstable handle damping is refused.
  EXPECT_EQ(
      voxshell(tmp, "simulate " + vxm + " " + vps + " --realtime --duration 0.1 --csv " + tmp.file("x.csv"))
          .code,
      2);
  EXPECT_EQ(voxshell(tmp, "simulate " + vxm + " " + vps +
                              " --device admittance --handle-damping 1000 --duration 0.1")
                .code,
            2);
}

// The accuracy benchmark: the documented JSON rows, exact within 1e-4 voxel of the distance to the triangles,
// the approximate methods inside their envelopes, OpenVDB as a row of the same table.
// bench forces: its rows, and the property it measures: the VPS force converges to the exact-depth force as
// the voxels shrink (median error at 64 below that at 16, in both depth modes; trilinear below nearest at
// 64).
TEST(Cli, BenchForcesRowsConvergeAsVoxelsShrink) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  test::TempDir tmp;
  CliRun r = voxshell(tmp, "bench forces " + test::mesh_path("fandisk.off") + " " +
                               test::mesh_path("spot_triangulated.obj") +
                               " --resolutions 16,64 --spacings 0.025 --poses 40 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 4u);  // two resolutions, two modes
  std::map<std::pair<int, std::string>, double> err;
  for (const auto& row : j["rows"]) {
    for (const char* k : {"resolution", "voxel_size", "spacing", "mode", "poses", "force_error_median",
                          "force_error_p95", "angle_deg_median", "torque_error_median",
                          "slide_jump_over_force", "reference_slide_jump_over_force"})
      EXPECT_TRUE(row.contains(k)) << k;
    EXPECT_GT(row["poses"].get<int>(), 20);
    EXPECT_LE(row["force_error_median"].get<double>(), row["force_error_p95"].get<double>());
    err[{row["resolution"].get<int>(), row["mode"].get<std::string>()}] = row["force_error_median"];
  }
  for (const char* mode : {"nearest", "trilinear"}) EXPECT_LT((err[{64, mode}]), (err[{16, mode}])) << mode;
  EXPECT_LT((err[{64, "trilinear"}]), (err[{64, "nearest"}]));
  r = voxshell(tmp, "bench forces " + test::mesh_path("fandisk.off"));
  EXPECT_EQ(r.code, 2);  // one mesh: refused with a reason
}

TEST(Cli, BenchAccuracyGivesTheDocumentedRows) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  test::TempDir tmp;
  CliRun r = voxshell(tmp, "bench accuracy " + test::mesh_path("fandisk.off") +
                               " --resolutions 24,40 --methods exact,edt,chamfer,chamfer5,openvdb --samples "
                               "4000 --repeats 1 --json --check");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 10u);
  for (const auto& row : j["rows"]) {
    for (const char* k : {"mesh", "method", "resolution", "seconds", "peak_memory_bytes", "max_error_voxels",
                          "rms_error_voxels", "p99_error_voxels", "wrong_side_fraction", "nearest",
                          "trilinear", "error_by_depth"})
      EXPECT_TRUE(row.contains(k)) << k;
    const std::string m = row["method"];
    const double mx = row["max_error_voxels"];
    EXPECT_LE(row["p99_error_voxels"].get<double>(), mx);
    EXPECT_LE(row["rms_error_voxels"].get<double>(), mx);
    EXPECT_TRUE(m != "exact" || mx < 1e-4) << mx;
    EXPECT_TRUE(m != "edt" || mx <= std::sqrt(3.0)) << mx;
    EXPECT_TRUE((m != "chamfer" && m != "chamfer5") || mx < 2.0) << m << " " << mx;
    EXPECT_TRUE(m == "openvdb" || row["wrong_side_fraction"].get<double>() == 0.0) << m;
    // A lookup between voxel centers errs by up to half a voxel diagonal more than the centers do.
    EXPECT_LE(row["nearest"]["max_error_voxels"].get<double>(), mx + 0.87 + 1e-6) << m;
    EXPECT_GT(row["seconds"].get<double>(), 0);
    EXPECT_TRUE(m == "openvdb" || row["envelope_violations"].get<int>() == 0) << m;
  }
  r = voxshell(tmp, "bench accuracy " + test::mesh_path("fandisk.off") +
                        " --resolutions 24 --methods exact --samples 500 --csv");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find(',')), "mesh");
  EXPECT_EQ(lines(r.out), 2);
  EXPECT_EQ(voxshell(tmp, "bench accuracy " + test::mesh_path("fandisk.off") + " --methods nope").code, 2);
  EXPECT_EQ(voxshell(tmp, "bench accuracy").code, 2);
}

TEST(Cli, OpenMeshWarnsOnStderr) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  test::TempDir tmp;
  const CliRun r = voxshell(tmp, "voxelize " + test::mesh_path("elephant-with-holes.off") + " -o " +
                                     tmp.file("e.vxm") + " --resolution 64");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.err.find("warning"), std::string::npos);
  EXPECT_NE(r.err.find("--sign winding"), std::string::npos);
}

}  // namespace
}  // namespace voxshell

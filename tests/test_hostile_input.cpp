// Issue 20's defects, one regression test each where the readers' own tests (test_mesh_readers.cpp) do not
// hold them: outputs that must be refused or left intact, temporaries removed on a signal and after a kill,
// option values that must be refused where they are parsed, voxshell files whose checksums are right and
// whose payloads are not, and inputs that must not block.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/mesh_check.h"
#include "core/proc_stats.h"
#include "formats/atomic_file.h"
#include "formats/pointshell_file.h"
#include "formats/voxmap_file.h"
#include "pointshell/point_shell.h"
#include "tests/cli_run.h"
#include "tests/test_util.h"
#include "voxelizer/voxelize.h"
#include "voxshell/pointshell.h"
#include "voxshell/voxmap.h"

namespace voxshell {
namespace {

using test::CliRun;
using test::voxshell;

// The names in a folder that voxshell's temporaries would have.
int temporaries_in(const std::string& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().find(".voxshell-tmp.") != std::string::npos) ++n;
  return n;
}

std::string small_mesh(const test::TempDir& tmp) {
  const std::string path = tmp.file("box.obj");
  EXPECT_TRUE(write_mesh_obj(test::make_box({0, 0, 0}, {1, 1, 1}), path).ok());
  return path;
}

TEST(HostileOutputs, AnOutputThatIsAnInputOrNoRegularFileIsRefused) {
  test::TempDir tmp;
  const std::string mesh = small_mesh(tmp);
  const std::string before = read_file_bytes(mesh).value();
  ASSERT_EQ(::symlink(mesh.c_str(), tmp.file("link.obj").c_str()), 0);
  ASSERT_EQ(::mkfifo(tmp.file("fifo").c_str(), 0600), 0);
  std::filesystem::create_directory(tmp.file("dir"));
  for (const std::string& out : {mesh, tmp.file("link.obj"), tmp.file("fifo"), std::string("/dev/null"),
                                 tmp.file("dir"), std::string()}) {
    for (const std::string& cmd : {"voxelize " + mesh + " --resolution 8 -q -o '" + out + "'",
                                   "pointshell " + mesh + " --points 50 -q -o '" + out + "'"}) {
      const CliRun r = voxshell(tmp, cmd);
      EXPECT_EQ(r.code, 2) << cmd << "\n" << r.err;
      EXPECT_NE(r.err.find("voxshell: error: "), std::string::npos) << r.err;
    }
  }
  EXPECT_EQ(read_file_bytes(mesh).value(), before);  // the input is untouched
  struct stat st {};
  ASSERT_EQ(::lstat(tmp.file("fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  // The same for the commands that write from a voxmap or a point shell.
  ASSERT_EQ(voxshell(tmp, "voxelize " + mesh + " --resolution 8 -q -o " + tmp.file("m.vxm")).code, 0);
  ASSERT_EQ(voxshell(tmp, "pointshell " + mesh + " --points 50 -q -o " + tmp.file("s.vps")).code, 0);
  EXPECT_EQ(voxshell(tmp, "slice " + tmp.file("m.vxm") + " -o " + tmp.file("m.vxm")).code, 2);
  EXPECT_EQ(voxshell(tmp, "export " + tmp.file("m.vxm") + " --vdb " + tmp.file("m.vxm")).code, 2);
  EXPECT_EQ(voxshell(tmp, "export " + tmp.file("s.vps") + " --ply " + tmp.file("s.vps")).code, 2);
  EXPECT_TRUE(read_voxmap(tmp.file("m.vxm")).ok());
  EXPECT_TRUE(read_pointshell(tmp.file("s.vps")).ok());
  EXPECT_EQ(temporaries_in(tmp.path()), 0);
}

TEST(HostileOutputs, LongNamesSymlinksAndFailedWritesKeepWhatWasThere) {
  test::TempDir tmp;
  const std::string mesh = small_mesh(tmp);
  // A legal 252-byte name: the temporary's name is shortened to fit, not the output's.
  const std::string long_name = tmp.file(std::string(248, 'v') + ".vxm");
  CliRun r = voxshell(tmp, "voxelize " + mesh + " --resolution 8 -q -o " + long_name);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(read_voxmap(long_name).ok());
  // A symlink is written through: the link stays, its target gets the voxmap.
  ASSERT_EQ(::symlink("target.vxm", tmp.file("out.vxm").c_str()), 0);
  r = voxshell(tmp, "voxelize " + mesh + " --resolution 8 -q -o " + tmp.file("out.vxm"));
  EXPECT_EQ(r.code, 0) << r.err;
  struct stat st {};
  ASSERT_EQ(::lstat(tmp.file("out.vxm").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  EXPECT_TRUE(read_voxmap(tmp.file("target.vxm")).ok());
  // A failing run leaves the output that was there as it was.
  const std::string good = read_file_bytes(tmp.file("target.vxm")).value();
  std::ofstream(tmp.file("bad.obj")) << "v 0 0 0\nv 1 0 0\nv 0 1 nan\nf 1 2 3\n";
  r = voxshell(tmp, "voxelize " + tmp.file("bad.obj") + " --resolution 8 -q -o " + tmp.file("out.vxm"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.obj: line 3: vertex 2 has a non-finite coordinate"), std::string::npos) << r.err;
  EXPECT_EQ(read_file_bytes(tmp.file("target.vxm")).value(), good);
  EXPECT_EQ(temporaries_in(tmp.path()), 0);
}

// A process stopped by SIGTERM (or SIGINT, SIGHUP) removes the temporaries it was writing, then ends as the
// signal would have ended it.
TEST(HostileOutputs, TemporariesGoWithTheSignalThatStopsTheWriter) {
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    test::TempDir tmp;
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      install_temp_cleanup();
      AtomicFile out(tmp.file("out.vxm"));
      if (!out.ok()) ::_exit(3);
      std::ofstream(out.temp_path()) << "half a voxmap";
      ::raise(sig);
      ::_exit(4);  // not reached
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << sig << " " << status;
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_EQ(temporaries_in(tmp.path()), 0) << sig;
    EXPECT_FALSE(std::filesystem::exists(tmp.file("out.vxm")));
  }
}

// A temporary a killed writer left (SIGKILL cannot be caught) is removed by the next write to the same
// output.
TEST(HostileOutputs, TheNextWriteRemovesAKilledWritersTemporary) {
  test::TempDir tmp;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    AtomicFile out(tmp.file("out.vxm"));
    std::ofstream(out.temp_path()) << "half a voxmap";
    ::raise(SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_EQ(temporaries_in(tmp.path()), 1);
  // Another process's live temporary stays: this one's own pid names it.
  std::ofstream(tmp.file(".out.vxm.voxshell-tmp." + std::to_string(::getppid()))) << "live";
  ASSERT_TRUE(write_file_atomic(tmp.file("out.vxm"), "new", 3).ok());
  EXPECT_EQ(read_file_bytes(tmp.file("out.vxm")).value(), "new");
  EXPECT_EQ(temporaries_in(tmp.path()), 1);
  EXPECT_TRUE(std::filesystem::exists(tmp.file(".out.vxm.voxshell-tmp." + std::to_string(::getppid()))));
}

// voxelize stopped by SIGTERM and SIGINT (Ctrl-C) while it works: no temporary, no output.
TEST(HostileOutputs, AStoppedVoxelizeLeavesNothing) {
  VOXSHELL_REQUIRE_SHARED_MESHES();
  for (const char* sig : {"TERM", "INT"}) {
    test::TempDir tmp;
    const std::string cmd = std::string("timeout -s ") + sig + " 1 " + VOXSHELL_CLI + " voxelize " +
                            test::mesh_path("armadillo.off") + " --resolution 400 -q -o " +
                            tmp.file("a.vxm") + " 2>/dev/null";
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WEXITSTATUS(status), 124)
        << sig << ": it finished within a second; the test needs a longer run";
    EXPECT_EQ(temporaries_in(tmp.path()), 0) << sig;
    EXPECT_FALSE(std::filesystem::exists(tmp.file("a.vxm"))) << sig;
  }
}

TEST(HostileOptions, NonFiniteAndOutOfRangeValuesAreUsageErrors) {
  test::TempDir tmp;
  const std::string mesh = small_mesh(tmp);
  ASSERT_EQ(voxshell(tmp, "voxelize " + mesh + " --resolution 8 -q -o " + tmp.file("m.vxm")).code, 0);
  ASSERT_EQ(voxshell(tmp, "pointshell " + mesh + " --points 50 --mass 1 -q -o " + tmp.file("s.vps")).code, 0);
  const std::string vxm = tmp.file("m.vxm"), vps = tmp.file("s.vps"), out = " -o " + tmp.file("o.vxm");
  for (const std::string& args : {
           "voxelize " + mesh + out + " --voxel-size nan",
           "voxelize " + mesh + out + " --voxel-size 1e300",
           "voxelize " + mesh + out + " --voxel-size 1e-300",
           "voxelize " + mesh + out + " --voxel-size -1",
           "voxelize " + mesh + out + " --resolution 8 --band-out 2147483647",
           "voxelize " + mesh + out + " --resolution 8 --band-out 1e12",
           "voxelize " + mesh + out + " --resolution 8 --band-out inf",
           "voxelize " + mesh + out + " --resolution 8 --band-in nan",
           "pointshell " + mesh + " -o " + tmp.file("o.vps") + " --spacing nan",
           "pointshell " + mesh + " -o " + tmp.file("o.vps") + " --points 50 --mass -1",
           "simulate " + vxm + " " + vps + " --push 0,0,-0.1 --stiffness nan",
           "simulate " + vxm + " " + vps + " --push 0,0,-0.1 --stiffness -5",
           "simulate " + vxm + " " + vps + " --push 0,0,-0.1 --stiffness inf",
           "simulate " + vxm + " " + vps + " --push 0,0,nan",
           "simulate " + vxm + " " + vps + " --push 0,0,1,5",
           "simulate " + vxm + " " + vps + " --push 0,0,-0.1 --rate nan",
           "force " + vxm + " " + vps + " --stiffness nan",
           "force " + vxm + " " + vps +
               " --stiffness 1 --pose "
               "\"0 0 nan 1 0 0 0\"",
           "slice " + vxm + " --at nan -o " + tmp.file("s.png"),
           "slice " + vxm + " --at 2 -o " + tmp.file("s.png"),
       }) {
    const CliRun r = voxshell(tmp, args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
  }
  EXPECT_EQ(temporaries_in(tmp.path()), 0);
  EXPECT_FALSE(std::filesystem::exists(tmp.file("o.vxm")));
  // A directory where a points file is expected: an input error, not silence.
  std::filesystem::create_directory(tmp.file("dir"));
  EXPECT_EQ(voxshell(tmp, "query " + vxm + " --points " + tmp.file("dir")).code, 1);
}

// Reading a FIFO would block forever: inputs are refused unless they are regular files.
TEST(HostileInputs, AFifoIsRefusedWithoutBlocking) {
  test::TempDir tmp;
  ASSERT_EQ(::mkfifo(tmp.file("f.vxm").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo(tmp.file("f.obj").c_str(), 0600), 0);
  for (const std::string& args : {"inspect " + tmp.file("f.vxm"), "check " + tmp.file("f.obj")}) {
    const CliRun r =
        voxshell(tmp, "--version >/dev/null; timeout 20 " + std::string(VOXSHELL_CLI) + " " + args);
    EXPECT_EQ(r.code, 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("not a file to read"), std::string::npos) << r.err;
  }
}

// A checksum proves integrity, not sanity: payloads voxshell's writer would never produce, with both
// checksums right, are refused when the file opens, so that nothing downstream renders them.
TEST(HostileInputs, SanePayloadsOnlyOpen) {
  VoxelizeOptions vo;
  vo.resolution = 12;
  auto vm = voxelize(test::make_box({0, 0, 0}, {1, 1, 1}), vo);
  ASSERT_TRUE(vm.ok());
  vs_voxmap map;
  for (float bad : {NAN, INFINITY, 3e38f}) {
    VoxmapData m = vm.value();
    m.values[m.count() / 2] = bad;
    const std::string b = encode_voxmap(m, VS_ENCODING_F32);
    const vs_status st = vs_voxmap_open(b.data(), b.size(), 0, &map);
    EXPECT_TRUE(st == VS_ERR_BAD_PAYLOAD || st == VS_ERR_BAD_HEADER) << bad << " " << st;
  }
  VoxmapData classes = vm.value();
  classes.classes[5] = 3;
  const std::string cb = encode_voxmap(classes, VS_ENCODING_F32);
  EXPECT_EQ(vs_voxmap_open(cb.data(), cb.size(), 0, &map), VS_ERR_BAD_PAYLOAD);
  const std::string good = encode_voxmap(vm.value(), VS_ENCODING_I16);
  EXPECT_EQ(vs_voxmap_open(good.data(), good.size(), 0, &map), VS_OK);

  PointShellOptions po;
  po.points = 300;
  po.mass = 1;
  auto ps = build_point_shell(test::make_icosphere({0, 0, 0}, 0.3, 3), po);
  ASSERT_TRUE(ps.ok());
  vs_pointshell shell;
  const std::string ok = encode_pointshell(ps.value());
  ASSERT_EQ(vs_pointshell_open(ok.data(), ok.size(), 0, &shell), VS_OK);
  auto refused = [&](const char* what, auto change) {
    PointShellData s = ps.value();
    change(s);
    const std::string b = encode_pointshell(s);
    EXPECT_EQ(vs_pointshell_open(b.data(), b.size(), 0, &shell), VS_ERR_BAD_PAYLOAD) << what;
  };
  // The report: normals of length 1,700 gave a 14,000x force; zero-radius spheres lost 25 % of the contacts.
  refused("long normal", [](PointShellData& s) { s.normals[7] = {1700, 0, 0}; });
  refused("zero normal", [](PointShellData& s) { s.normals[7] = {0, 0, 0}; });
  refused("zero radii", [](PointShellData& s) {
    for (auto& n : s.nodes) n.radius = 0;
  });
  refused("point outside its box", [](PointShellData& s) { s.points[3][0] = 50; });
  refused("NaN point", [](PointShellData& s) { s.points[3][1] = NAN; });
}

// The memory guard counts an address-space limit (ulimit -v, a batch system's): voxelize's memory check used
// to read only MemAvailable, so a grid that fit the machine but not the limit aborted on allocation.
TEST(HostileInputs, TheMemoryGuardCountsAnAddressSpaceLimit) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // A limit 1 GiB above what the process has mapped: about 1 GiB is left, far less than the machine has.
    std::ifstream status("/proc/self/status");
    std::string line;
    uint64_t mapped_kib = 0;
    while (std::getline(status, line))
      if (line.rfind("VmSize:", 0) == 0) mapped_kib = std::stoull(line.substr(7));
    const uint64_t gib = uint64_t(1) << 30;
    struct rlimit limit {};
    limit.rlim_cur = limit.rlim_max = rlim_t(mapped_kib * 1024 + gib);
    if (mapped_kib == 0 || ::setrlimit(RLIMIT_AS, &limit) != 0) ::_exit(3);
    const uint64_t left = available_memory();
    ::_exit(left <= gib && left > gib / 2 ? 0 : 4);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

// A polygon fanned into thin triangles makes every triangle's box overlap every other's: the
// self-intersection test stops at its budget and says so, instead of examining n^2 / 2 pairs.
TEST(HostileInputs, TheSelfIntersectionTestStopsAtItsBudget) {
  TriangleMesh fan;
  const int n = 3000;
  for (int i = 0; i < n; ++i)
    fan.vertices.push_back({std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0});
  for (int i = 1; i + 1 < n; ++i) fan.triangles.push_back({0, uint32_t(i), uint32_t(i + 1)});
  const SelfIntersections capped = find_self_intersections(fan, nullptr, 20000);
  EXPECT_FALSE(capped.complete);
  EXPECT_EQ(capped.candidates, 20000u);
  EXPECT_EQ(capped.pairs, 0u);  // a convex fan does not intersect itself
  const SelfIntersections sphere =
      find_self_intersections(test::make_icosphere({0, 0, 0}, 1, 3), nullptr, self_intersection_budget(1280));
  EXPECT_TRUE(sphere.complete);
  EXPECT_EQ(sphere.pairs, 0u);
  const MeshCheck c = check_mesh(fan);
  EXPECT_TRUE(c.self_intersections_complete);  // 4.5 million pairs: within 64 a triangle and 50 million
}

// OpenVDB's transforms cannot hold a voxel below about 1.45e-5 units: a clear error, not an abort.
TEST(HostileInputs, VoxelsOpenVdbCannotHoldAreAnError) {
  test::TempDir tmp;
  VoxelizeOptions vo;
  vo.voxel_size = 1e-6;
  auto vm = voxelize(test::make_box({0, 0, 0}, {1e-5, 1e-5, 1e-5}), vo);
  ASSERT_TRUE(vm.ok()) << vm.status().message();
  ASSERT_TRUE(write_voxmap(vm.value(), VS_ENCODING_F32, tmp.file("tiny.vxm")).ok());
  const CliRun r = voxshell(tmp, "export " + tmp.file("tiny.vxm") + " --vdb " + tmp.file("tiny.vdb"));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("OpenVDB cannot hold a voxel size"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.file("tiny.vdb")));
  EXPECT_EQ(temporaries_in(tmp.path()), 0);
}

}  // namespace
}  // namespace voxshell

// voxshell force VOXMAP POINTSHELL --pose ... --stiffness K: the VPS contact wrench of one pose
// (runtime/include/voxshell/contact.h), as a haptic loop would compute it in one tick.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/common.h"
#include "voxshell/contact.h"

namespace voxshell::cli {
namespace {

struct Args {
  std::string map, shell, pose = "0 0 0 1 0 0 0", interp = "nearest";
  double stiffness = 0;
  bool json = false;
};

int run_force(const Args& a) {
  vs_pose pose;
  if (!parse_pose(a.pose, &pose))
    return fail(
        "force: --pose needs exactly seven finite numbers \"tx ty tz qw qx qy qz\" (a non-zero quaternion)",
        2);
  rt::Voxmap map;
  rt::PointShell file_shell;
  if (int rc = open_voxmap_and_shell(a.map, a.shell, map, file_shell)) return rc;
  const vs_pointshell& shell = file_shell.view();
  vs_status st;
  const vs_contact_result r =
      rt::contact(map.view(), shell, pose, a.stiffness,
                  a.interp == "trilinear" ? VS_DEPTH_TRILINEAR : VS_DEPTH_NEAREST, &st);
  if (st != VS_OK)
    return fail("force: the pose is not a finite rotation and translation (a zero quaternion?)");
  if (a.json) {
    nlohmann::json j;
    j["force"] = {r.force[0], r.force[1], r.force[2]};
    j["torque"] = {r.torque[0], r.torque[1], r.torque[2]};
    j["contacts"] = r.contacts;
    j["points"] = shell.point_count;
    j["max_depth"] = r.max_depth;
    j["evaluated"] = r.evaluated;
    j["skipped_clusters"] = r.skipped_clusters;
    j["frame"] = "voxmap";
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("force     %.9g %.9g %.9g\ntorque    %.9g %.9g %.9g (about the shell's center of mass)\n",
              r.force[0], r.force[1], r.force[2], r.torque[0], r.torque[1], r.torque[2]);
  std::printf("contacts  %u of %u points (%u evaluated, %u clusters skipped), largest depth %.9g\n",
              r.contacts, shell.point_count, r.evaluated, r.skipped_clusters, r.max_depth);
  return 0;
}

}  // namespace

void add_force(CLI::App& app, Runner& run) {
  auto a = std::make_shared<Args>();
  CLI::App* c =
      app.add_subcommand("force", "The contact force and torque of a point shell at a pose in a voxmap");
  c->add_option("voxmap", a->map, "The static object (.vxm)")->required();
  c->add_option("pointshell", a->shell, "The dynamic object (.vps)")->required();
  c->add_option("--pose", a->pose, "Shell frame to voxmap frame: \"tx ty tz qw qx qy qz\"")
      ->capture_default_str();
  c->add_option("--stiffness", a->stiffness, "Force per unit depth per point (N/m)")
      ->required()
      ->check(finite_non_negative());
  c->add_option("--interp", a->interp,
                "Depth: nearest (voxel depth plus the tangent-plane term) or trilinear")
      ->check(CLI::IsMember({"nearest", "trilinear"}))
      ->capture_default_str();
  c->add_flag("--json", a->json, "Machine-readable output");
  c->callback([a, &run] { run = [a] { return run_force(*a); }; });
}

}  // namespace voxshell::cli

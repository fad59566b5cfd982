// Contacts of posed shells against posed voxmaps in a common world frame (voxshell/contact.h): the relative
// pose of each pair, a bounding-volume test that culls pairs far apart before any point is read, and the
// wrench turned back into the world.
#include <cmath>
#include <cstring>

#include "quaternion.h"
#include "voxshell/contact.h"

namespace {

using voxshell::detail::qrotate;
using voxshell::detail::qunit;

bool finite3(const double* v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// The shell's pose in the voxmap's frame: conj(qm) (x - pm) after qs x + ps.
bool relative(const vs_pose& map_pose, const vs_pose& shell_pose, vs_pose& rel, double qm[4]) {
  double qs[4];
  if (!finite3(map_pose.p) || !finite3(shell_pose.p) || !qunit(map_pose.q, qm) || !qunit(shell_pose.q, qs))
    return false;
  voxshell::detail::pose_in_frame(map_pose.p, qm, shell_pose.p, qs, rel.p, rel.q);
  return true;
}

}  // namespace

extern "C" vs_status vs_contact_posed(const vs_voxmap* map, const vs_pose* map_pose,
                                      const vs_pointshell* shell, const vs_pose* shell_pose,
                                      const vs_contact_params* params, vs_contact_result* out) {
  if (!out) return VS_ERR_INVALID_ARGUMENT;
  std::memset(out, 0, sizeof *out);
  if (!map || !map_pose || !shell || !shell_pose || !params) return VS_ERR_INVALID_ARGUMENT;
  vs_pose rel;
  double qm[4];
  if (!relative(*map_pose, *shell_pose, rel, qm)) return VS_ERR_INVALID_ARGUMENT;
  vs_contact_result r;
  const vs_status st = vs_contact_pair(map, shell, &rel, params, &r);
  if (st != VS_OK) return st;
  *out = r;
  qrotate(qm, r.force, out->force);
  qrotate(qm, r.torque, out->torque);
  return VS_OK;
}

extern "C" vs_status vs_contact_scene(const vs_voxmap* const* maps, const vs_pose* map_poses,
                                      uint32_t map_count, const vs_pointshell* const* shells,
                                      const vs_pose* shell_poses, uint32_t shell_count,
                                      const vs_contact_params* params, vs_contact_result* per_shell,
                                      uint32_t* culled_pairs) {
  if (culled_pairs) *culled_pairs = 0;
  if (!per_shell || (map_count && (!maps || !map_poses)) || (shell_count && (!shells || !shell_poses)) ||
      !params)
    return VS_ERR_INVALID_ARGUMENT;
  for (uint32_t s = 0; s < shell_count; ++s) std::memset(&per_shell[s], 0, sizeof per_shell[s]);
  uint32_t culled = 0;
  for (uint32_t s = 0; s < shell_count; ++s) {
    const vs_pointshell* sh = shells[s];
    if (!sh || !sh->nodes || sh->node_count == 0) return VS_ERR_INVALID_ARGUMENT;
    for (uint32_t m = 0; m < map_count; ++m) {
      const vs_voxmap* mp = maps[m];
      if (!mp) return VS_ERR_INVALID_ARGUMENT;
      vs_pose rel;
      double qm[4];
      if (!relative(map_poses[m], shell_poses[s], rel, qm)) return VS_ERR_INVALID_ARGUMENT;
      // Pair culling: the shell's root sphere against the voxmap's grid box, both in the voxmap's frame.
      const vs_pointshell_node& root = sh->nodes[0];
      const double c_local[3] = {root.center[0], root.center[1], root.center[2]};
      double c[3];
      qrotate(rel.q, c_local, c);
      double d2 = 0;
      for (int a = 0; a < 3; ++a) {
        const double x = c[a] + rel.p[a];
        const double lo = mp->origin[a], hi = lo + double(mp->dims[a]) * mp->voxel_size;
        const double d = x < lo ? lo - x : (x > hi ? x - hi : 0);
        d2 += d * d;
      }
      if (d2 > double(root.radius) * double(root.radius)) {
        ++culled;
        continue;
      }
      vs_contact_result r;
      const vs_status st = vs_contact_pair(mp, sh, &rel, params, &r);
      if (st != VS_OK) return st;
      double f[3], t[3];
      qrotate(qm, r.force, f);
      qrotate(qm, r.torque, t);
      std::memcpy(r.force, f, sizeof f);
      std::memcpy(r.torque, t, sizeof t);
      vs_contact_accumulate(&per_shell[s], &r);
    }
  }
  if (culled_pairs) *culled_pairs = culled;
  return VS_OK;
}

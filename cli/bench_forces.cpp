// voxshell bench forces STATIC DYNAMIC [--resolutions 32,64,128] [--spacings 0.05,0.025,0.0125] [--poses N]
// [--json]: how close the VPS contact wrench comes to the one exact depths would give.
//
// Scene: STATIC is voxelized (exact distance, whole interior) at each resolution; DYNAMIC is scaled so that
// its bounding-box diagonal is 0.3 of STATIC's and sampled into a point shell at each spacing (a fraction of
// that diagonal). Random contact poses: a point on STATIC's surface (area-weighted), a uniformly random
// orientation, and the shell's centre of mass 0.3 to 1 of its bounding radius out along the surface normal; a
// pose counts when between 1 and half of the shell's points are inside STATIC. Reference: the same sum F =
// sum k d_i n_i, M = sum (P_i - C) x F_i with d_i the exact depth of P_i (distance to STATIC's triangles
// through a BVH, inside by the generalized winding number), no voxels. Reported per resolution, spacing and
// depth mode: the relative force error |F - F_ref| / |F_ref| and the angle between F and F_ref (median and
// 95th percentile over the poses), the relative torque error. Continuity: from the first pose the shell
// slides along the surface's tangent in steps of a tenth of a voxel for four voxels; the largest change of F
// between neighbouring steps, over the median |F| of the slide, for each mode and for the reference.
#include "cli/bench_forces.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>

#include "cli/common.h"
#include "formats/mesh.h"
#include "formats/pointshell_file.h"
#include "formats/voxmap_file.h"
#include "pointshell/point_shell.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/fast_winding_number.h"
#include "voxelizer/voxelize.h"
#include "voxshell/contact.h"

namespace voxshell::cli {
namespace {

// Exact depth below STATIC's surface: the distance to the nearest triangle where the winding number says
// inside, else 0.
struct ExactDepth {
  TriangleBvh bvh;
  FastWindingNumber winding;
  ExactDepth(const TriangleMesh& m, std::vector<Triangle> tris)
      : bvh(std::move(tris)), winding(m.vertices, m.triangles) {}
  double operator()(Vec3 p) const {
    if (winding(p) < 0.5) return 0;
    return std::sqrt(bvh.nearest(p, HUGE_VAL).dist2);
  }
};

void rotate(const double q[4], const double v[3], double out[3]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double t[3] = {2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])};
  out[0] = v[0] + w * t[0] + (y * t[2] - z * t[1]);
  out[1] = v[1] + w * t[1] + (z * t[0] - x * t[2]);
  out[2] = v[2] + w * t[2] + (x * t[1] - y * t[0]);
}

struct Wrench {
  Vec3 f{0, 0, 0}, m{0, 0, 0};
  uint32_t contacts = 0;
};

// The reference wrench of `shell` at `pose`: exact depths, the lecture's sum, no 1/N.
Wrench reference(const ExactDepth& depth, const vs_pointshell& shell, const vs_pose& pose, double k) {
  Wrench w;
  double c[3];
  rotate(pose.q, shell.center_of_mass, c);
  const Vec3 C{c[0] + pose.p[0], c[1] + pose.p[1], c[2] + pose.p[2]};
  for (uint32_t i = 0; i < shell.point_count; ++i) {
    const double pl[3] = {shell.points[3 * i], shell.points[3 * i + 1], shell.points[3 * i + 2]};
    const double nl[3] = {shell.normals[3 * i], shell.normals[3 * i + 1], shell.normals[3 * i + 2]};
    double p[3], n[3];
    rotate(pose.q, pl, p);
    rotate(pose.q, nl, n);
    const Vec3 P{p[0] + pose.p[0], p[1] + pose.p[1], p[2] + pose.p[2]};
    const double d = depth(P);
    if (!(d > 0)) continue;
    const Vec3 F = Vec3{n[0], n[1], n[2]} * (k * d);
    w.f += F;
    w.m += cross(P - C, F);
    ++w.contacts;
  }
  return w;
}

Wrench vps(const vs_voxmap& map, const vs_pointshell& shell, const vs_pose& pose, double k, uint32_t mode) {
  const vs_contact_params params{k, mode, 0, 0};
  vs_contact_result r{};
  vs_contact_pair(&map, &shell, &pose, &params, &r);
  return {{r.force[0], r.force[1], r.force[2]}, {r.torque[0], r.torque[1], r.torque[2]}, r.contacts};
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
}

double angle_deg(Vec3 a, Vec3 b) {
  const double na = norm(a), nb = norm(b);
  if (!(na > 0) || !(nb > 0)) return 90;
  return std::acos(std::clamp(dot(a, b) / (na * nb), -1.0, 1.0)) * 180 / M_PI;
}

}  // namespace

int run_bench_forces(const ForcesArgs& a) {
  auto sm = load_mesh(a.static_mesh);
  if (!sm.ok()) return fail(sm.status().message(), 1);
  auto dm = load_mesh(a.dynamic_mesh);
  if (!dm.ok()) return fail(dm.status().message(), 1);
  const TriangleMesh& S = sm.value();
  TriangleMesh D = dm.value();
  const double s_diag = norm(S.bbox_max() - S.bbox_min());
  {
    const Vec3 mid = (D.bbox_min() + D.bbox_max()) * 0.5;
    const double scale = 0.3 * s_diag / norm(D.bbox_max() - D.bbox_min());
    for (Vec3& p : D.vertices) p = (p - mid) * scale;
  }
  const double d_diag = norm(D.bbox_max() - D.bbox_min());
  const double k = 1000;  // N/m per point: forces scale with it, relative errors do not

  std::vector<Triangle> tris(S.triangles.size());
  std::vector<double> cum(S.triangles.size());
  double area = 0;
  for (size_t t = 0; t < tris.size(); ++t) {
    const auto& f = S.triangles[t];
    tris[t] = {S.vertices[f[0]], S.vertices[f[1]], S.vertices[f[2]], uint32_t(t), false};
    tris[t].degenerate = is_degenerate(tris[t].a, tris[t].b, tris[t].c);
    area += 0.5 * norm(cross(tris[t].b - tris[t].a, tris[t].c - tris[t].a));
    cum[t] = area;
  }
  const ExactDepth depth(S, tris);

  // Shells, finest first (the poses are chosen with it).
  std::vector<double> spacings = a.spacings;
  std::sort(spacings.begin(), spacings.end());
  struct Shell {
    double spacing;
    std::string bytes;
    vs_pointshell view{};
  };
  std::vector<Shell> shells;
  for (double f : spacings) {
    PointShellOptions po;
    po.method = VS_SAMPLING_POISSON;
    po.spacing = f * d_diag;
    auto s = build_point_shell(D, po);
    if (!s.ok()) return fail("bench forces: " + a.dynamic_mesh + ": " + s.status().message(), 1);
    shells.push_back({po.spacing, encode_pointshell(s.value()), {}});
  }
  for (Shell& s : shells)
    if (vs_pointshell_open(s.bytes.data(), s.bytes.size(), 0, &s.view) != VS_OK)
      return fail("bench forces: the point shell does not open", 1);

  // Poses.
  std::mt19937_64 rng(a.seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> gauss;
  const vs_pointshell& finest = shells.front().view;
  double radius = 0;
  for (uint32_t i = 0; i < finest.point_count; ++i) {
    double r2 = 0;
    for (int c = 0; c < 3; ++c) r2 += std::pow(finest.points[3 * i + c] - finest.center_of_mass[c], 2);
    radius = std::max(radius, std::sqrt(r2));
  }
  struct Pose {
    vs_pose pose;
    Vec3 tangent;
  };
  std::vector<Pose> poses;
  for (int attempt = 0; attempt < 50 * a.poses && int(poses.size()) < a.poses; ++attempt) {
    const size_t t = size_t(std::lower_bound(cum.begin(), cum.end(), u01(rng) * area) - cum.begin());
    const Triangle& tri = tris[std::min(t, tris.size() - 1)];
    double r1 = std::sqrt(u01(rng)), r2 = u01(rng);
    const Vec3 s = tri.a * (1 - r1) + tri.b * (r1 * (1 - r2)) + tri.c * (r1 * r2);
    Vec3 n = cross(tri.b - tri.a, tri.c - tri.a);
    if (!(norm(n) > 0)) continue;
    n = n / norm(n);
    double q[4] = {gauss(rng), gauss(rng), gauss(rng), gauss(rng)};
    const double ql = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& x : q) x /= ql;
    const Vec3 com = s + n * (radius * (0.3 + 0.7 * u01(rng)));
    double c[3];
    rotate(q, finest.center_of_mass, c);
    vs_pose pose{{com.x - c[0], com.y - c[1], com.z - c[2]}, {q[0], q[1], q[2], q[3]}};
    const Wrench ref = reference(depth, finest, pose, k);
    if (ref.contacts == 0 || ref.contacts > finest.point_count / 2) continue;
    Vec3 tangent = cross(n, std::fabs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0});
    poses.push_back({pose, tangent / norm(tangent)});
  }
  if (poses.empty()) return fail("bench forces: no contact pose found between these meshes", 1);

  // References per shell (they do not depend on the voxmap).
  std::vector<std::vector<Wrench>> refs(shells.size());
  for (size_t s = 0; s < shells.size(); ++s)
    for (const Pose& p : poses) refs[s].push_back(reference(depth, shells[s].view, p.pose, k));

  nlohmann::json rows = nlohmann::json::array();
  if (!a.json)
    std::printf(
        "| resolution | voxel | spacing | spacing/voxel | mode | poses | force error median | p95 | "
        "angle median (deg) | p95 | torque error median | largest step jump / median force |\n"
        "|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int res : a.resolutions) {
    VoxelizeOptions opt;
    opt.resolution = res;
    auto vm = voxelize(S, opt);
    if (!vm.ok()) return fail("bench forces: " + a.static_mesh + ": " + vm.status().message(), 1);
    const std::string map_bytes = encode_voxmap(vm.value(), VS_ENCODING_F32);
    vs_voxmap map;
    if (vs_voxmap_open(map_bytes.data(), map_bytes.size(), 0, &map) != VS_OK)
      return fail("bench forces: the voxmap does not open", 1);
    const double h = vm->voxel_size;
    for (size_t s = 0; s < shells.size(); ++s) {
      const vs_pointshell& shell = shells[s].view;
      // The slide: 40 steps of h/10 along the first pose's tangent.
      auto slide = [&](auto&& wrench_at) {
        std::vector<double> mags;
        double jump = 0;
        Vec3 prev{0, 0, 0};
        for (int step = 0; step <= 40; ++step) {
          vs_pose p = poses[0].pose;
          const Vec3 off = poses[0].tangent * (step * h / 10);
          p.p[0] += off.x, p.p[1] += off.y, p.p[2] += off.z;
          const Vec3 f = wrench_at(p).f;
          if (step) jump = std::max(jump, norm(f - prev));
          mags.push_back(norm(f));
          prev = f;
        }
        const double med = quantile(mags, 0.5);
        return med > 0 ? jump / med : NAN;
      };
      const double ref_jump = slide([&](const vs_pose& p) { return reference(depth, shell, p, k); });
      for (uint32_t mode : {uint32_t(VS_DEPTH_NEAREST), uint32_t(VS_DEPTH_TRILINEAR)}) {
        std::vector<double> ferr, ang, terr;
        for (size_t i = 0; i < poses.size(); ++i) {
          const Wrench& r = refs[s][i];
          const Wrench v = vps(map, shell, poses[i].pose, k, mode);
          if (!(norm(r.f) > 0)) continue;
          ferr.push_back(norm(v.f - r.f) / norm(r.f));
          ang.push_back(angle_deg(v.f, r.f));
          if (norm(r.m) > 1e-3 * norm(r.f) * radius) terr.push_back(norm(v.m - r.m) / norm(r.m));
        }
        const double jump = slide([&](const vs_pose& p) { return vps(map, shell, p, k, mode); });
        const char* mode_name = mode == VS_DEPTH_NEAREST ? "nearest" : "trilinear";
        nlohmann::json row{{"resolution", res},
                           {"voxel_size", h},
                           {"spacing", shells[s].spacing},
                           {"spacing_over_voxel", shells[s].spacing / h},
                           {"points", shell.point_count},
                           {"mode", mode_name},
                           {"poses", ferr.size()},
                           {"force_error_median", quantile(ferr, 0.5)},
                           {"force_error_p95", quantile(ferr, 0.95)},
                           {"angle_deg_median", quantile(ang, 0.5)},
                           {"angle_deg_p95", quantile(ang, 0.95)},
                           {"torque_error_median", quantile(terr, 0.5)},
                           {"slide_jump_over_force", jump},
                           {"reference_slide_jump_over_force", ref_jump}};
        rows.push_back(row);
        if (!a.json)
          std::printf(
              "| %d | %.4g | %.4g | %.2f | %s | %zu | %.3f | %.3f | %.2f | %.2f | %.3f | %.3f (exact depths: "
              "%.3f) |\n",
              res, h, shells[s].spacing, shells[s].spacing / h, mode_name, ferr.size(), quantile(ferr, 0.5),
              quantile(ferr, 0.95), quantile(ang, 0.5), quantile(ang, 0.95), quantile(terr, 0.5), jump,
              ref_jump);
      }
    }
  }
  if (a.json) std::printf("%s\n", nlohmann::json{{"rows", rows}}.dump(1).c_str());
  return 0;
}

}  // namespace voxshell::cli

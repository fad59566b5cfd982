// Force accuracy (`voxshell bench forces`): how close the VPS contact wrench comes to the one exact depths
// would give.
//
// Scene: STATIC is voxelized (exact distance, whole interior) at each resolution; DYNAMIC is scaled so that
// its bounding-box diagonal is 0.3 of STATIC's and sampled into a point shell at each spacing (a fraction of
// that diagonal). Random contact poses: a point on STATIC's surface (area-weighted), a uniformly random
// orientation, and the shell's center of mass 0.3 to 1 of its bounding radius out along the surface normal; a
// pose counts when between 1 and half of the shell's points are inside STATIC. Reference: the same sum F =
// sum k d_i n_i, M = sum (P_i - C) x F_i with d_i the exact depth of P_i (distance to STATIC's triangles
// through a BVH, inside by the generalized winding number), no voxels. Reported per resolution, spacing and
// depth mode: the relative force error |F - F_ref| / |F_ref| and the angle between F and F_ref (median and
// 95th percentile over the poses), the relative torque error. Continuity: from the first pose the shell
// slides along the surface's tangent in steps of a tenth of a voxel for four voxels; the largest change of F
// between neighbouring steps, over the median |F| of the slide, for each mode and for the reference.
#include "benchmarks/forces_bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/stats.h"
#include "formats/mesh.h"
#include "formats/pointshell_file.h"
#include "formats/voxmap_file.h"
#include "pointshell/point_shell.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/fast_winding_number.h"
#include "voxelizer/voxelize.h"
#include "voxshell/contact.h"

namespace voxshell::bench {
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

struct Wrench {
  Vec3 f{0, 0, 0}, m{0, 0, 0};
  uint32_t contacts = 0;
};

// The reference wrench of `shell` at `pose`: exact depths, the lecture's sum, no 1/N.
Wrench reference(const ExactDepth& depth, const vs_pointshell& shell, const vs_pose& pose, double k) {
  Wrench w;
  double c[3];
  vs_pose_apply(&pose, shell.center_of_mass, c);
  const Vec3 C{c[0], c[1], c[2]};
  for (uint32_t i = 0; i < shell.point_count; ++i) {
    const double pl[3] = {shell.points[3 * i], shell.points[3 * i + 1], shell.points[3 * i + 2]};
    const double nl[3] = {shell.normals[3 * i], shell.normals[3 * i + 1], shell.normals[3 * i + 2]};
    double p[3], n[3];
    vs_pose_apply(&pose, pl, p);
    vs_pose_rotate(&pose, nl, n);
    const Vec3 P{p[0], p[1], p[2]};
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
  const vs_contact_params params{k, mode, 0, 0, VS_KERNEL_AUTO};
  vs_contact_result r{};
  vs_contact_pair(&map, &shell, &pose, &params, &r);
  return {{r.force[0], r.force[1], r.force[2]}, {r.torque[0], r.torque[1], r.torque[2]}, r.contacts};
}

double angle_deg(Vec3 a, Vec3 b) {
  const double na = norm(a), nb = norm(b);
  if (!(na > 0) || !(nb > 0)) return 90;
  return std::acos(std::clamp(dot(a, b) / (na * nb), -1.0, 1.0)) * 180 / M_PI;
}

// The quantile of samples, NaN for none (a row with no usable pose says so).
double quantile_or_nan(std::vector<double> v, double q) {
  return v.empty() ? NAN : quantile(v, q);
}

// The static mesh's triangles with their cumulative areas, for area-weighted surface points.
struct Surface {
  std::vector<Triangle> tris;
  std::vector<double> cum;
  double area = 0;
  explicit Surface(const TriangleMesh& S) : tris(S.triangles.size()), cum(S.triangles.size()) {
    for (size_t t = 0; t < tris.size(); ++t) {
      const auto& f = S.triangles[t];
      tris[t] = {S.vertices[f[0]], S.vertices[f[1]], S.vertices[f[2]], uint32_t(t), false};
      tris[t].degenerate = is_degenerate(tris[t].a, tris[t].b, tris[t].c);
      area += 0.5 * norm(cross(tris[t].b - tris[t].a, tris[t].c - tris[t].a));
      cum[t] = area;
    }
  }
};

struct Shell {
  double spacing;
  std::string bytes;
  vs_pointshell view{};
};

struct Pose {
  vs_pose pose;
  Vec3 tangent;
};

// Random contact poses, chosen with the finest shell: a point on the surface (area-weighted), a uniformly
// random orientation, the center of mass 0.3 to 1 of the shell's radius out along the normal; a pose counts
// when between 1 and half of the shell's points are inside.
std::vector<Pose> contact_poses(const Surface& surface, const ExactDepth& depth, const vs_pointshell& finest,
                                int want, uint64_t seed, double k, double* radius_out) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> gauss;
  double radius = 0;
  for (uint32_t i = 0; i < finest.point_count; ++i) {
    double r2 = 0;
    for (int c = 0; c < 3; ++c) r2 += std::pow(finest.points[3 * i + c] - finest.center_of_mass[c], 2);
    radius = std::max(radius, std::sqrt(r2));
  }
  *radius_out = radius;
  std::vector<Pose> poses;
  for (int attempt = 0; attempt < 50 * want && int(poses.size()) < want; ++attempt) {
    const size_t t =
        size_t(std::lower_bound(surface.cum.begin(), surface.cum.end(), u01(rng) * surface.area) -
               surface.cum.begin());
    const Triangle& tri = surface.tris[std::min(t, surface.tris.size() - 1)];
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
    const vs_pose turn{{0, 0, 0}, {q[0], q[1], q[2], q[3]}};
    vs_pose_rotate(&turn, finest.center_of_mass, c);
    vs_pose pose{{com.x - c[0], com.y - c[1], com.z - c[2]}, {q[0], q[1], q[2], q[3]}};
    const Wrench ref = reference(depth, finest, pose, k);
    if (ref.contacts == 0 || ref.contacts > finest.point_count / 2) continue;
    Vec3 tangent = cross(n, std::fabs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0});
    poses.push_back({pose, tangent / norm(tangent)});
  }
  return poses;
}

// The largest change of the force between neighbouring steps of a slide (40 steps of h/10 along the first
// pose's tangent), over the slide's median force.
template <class WrenchAt>
double slide_jump(const Pose& from, double h, WrenchAt&& wrench_at) {
  std::vector<double> mags;
  double jump = 0;
  Vec3 prev{0, 0, 0};
  for (int step = 0; step <= 40; ++step) {
    vs_pose p = from.pose;
    const Vec3 off = from.tangent * (step * h / 10);
    p.p[0] += off.x, p.p[1] += off.y, p.p[2] += off.z;
    const Vec3 f = wrench_at(p).f;
    if (step) jump = std::max(jump, norm(f - prev));
    mags.push_back(norm(f));
    prev = f;
  }
  const double med = quantile_or_nan(mags, 0.5);
  return med > 0 ? jump / med : NAN;
}

}  // namespace

StatusOr<std::vector<nlohmann::json>> measure_forces(
    const ForcesOptions& a, const std::function<void(const nlohmann::json&)>& on_row) {
  ASSIGN_OR_RETURN(const TriangleMesh S, load_mesh(a.static_mesh));
  ASSIGN_OR_RETURN(TriangleMesh D, load_mesh(a.dynamic_mesh));
  const double s_diag = norm(S.bbox_max() - S.bbox_min());
  {
    const Vec3 mid = (D.bbox_min() + D.bbox_max()) * 0.5;
    const double scale = 0.3 * s_diag / norm(D.bbox_max() - D.bbox_min());
    for (Vec3& p : D.vertices) p = (p - mid) * scale;
  }
  const double d_diag = norm(D.bbox_max() - D.bbox_min());
  const double k = 1000;  // N/m per point: forces scale with it, relative errors do not
  const Surface surface(S);
  const ExactDepth depth(S, surface.tris);

  // Shells, finest first (the poses are chosen with it).
  std::vector<double> spacings = a.spacings;
  std::sort(spacings.begin(), spacings.end());
  std::vector<Shell> shells;
  for (double f : spacings) {
    PointShellOptions po;
    po.method = VS_SAMPLING_POISSON;
    po.spacing = f * d_diag;
    ASSIGN_OR_RETURN(const PointShellData s, build_point_shell(D, po));
    shells.push_back({po.spacing, encode_pointshell(s), {}});
  }
  for (Shell& s : shells)
    if (vs_pointshell_open(s.bytes.data(), s.bytes.size(), 0, &s.view) != VS_OK)
      return Status{Code::kInternal, "the point shell does not open"};
  double radius = 0;
  const std::vector<Pose> poses =
      contact_poses(surface, depth, shells.front().view, a.poses, a.seed, k, &radius);
  if (poses.empty()) return Status{Code::kInvalidInput, "no contact pose found between these meshes"};
  // References per shell (they do not depend on the voxmap).
  std::vector<std::vector<Wrench>> refs(shells.size());
  for (size_t s = 0; s < shells.size(); ++s)
    for (const Pose& p : poses) refs[s].push_back(reference(depth, shells[s].view, p.pose, k));

  std::vector<nlohmann::json> rows;
  for (int res : a.resolutions) {
    VoxelizeOptions opt;
    opt.resolution = res;
    ASSIGN_OR_RETURN(const VoxmapData vm, voxelize(S, opt));
    const std::string map_bytes = encode_voxmap(vm, VS_ENCODING_F32);
    vs_voxmap map;
    if (vs_voxmap_open(map_bytes.data(), map_bytes.size(), 0, &map) != VS_OK)
      return Status{Code::kInternal, "the voxmap does not open"};
    const double h = vm.voxel_size;
    for (size_t s = 0; s < shells.size(); ++s) {
      const vs_pointshell& shell = shells[s].view;
      const double ref_jump =
          slide_jump(poses[0], h, [&](const vs_pose& p) { return reference(depth, shell, p, k); });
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
        const double jump =
            slide_jump(poses[0], h, [&](const vs_pose& p) { return vps(map, shell, p, k, mode); });
        nlohmann::json row{{"resolution", res},
                           {"voxel_size", h},
                           {"spacing", shells[s].spacing},
                           {"spacing_over_voxel", shells[s].spacing / h},
                           {"points", shell.point_count},
                           {"mode", mode == VS_DEPTH_NEAREST ? "nearest" : "trilinear"},
                           {"poses", ferr.size()},
                           {"force_error_median", quantile_or_nan(ferr, 0.5)},
                           {"force_error_p95", quantile_or_nan(ferr, 0.95)},
                           {"angle_deg_median", quantile_or_nan(ang, 0.5)},
                           {"angle_deg_p95", quantile_or_nan(ang, 0.95)},
                           {"torque_error_median", quantile_or_nan(terr, 0.5)},
                           {"slide_jump_over_force", jump},
                           {"reference_slide_jump_over_force", ref_jump}};
        if (on_row) on_row(row);
        rows.push_back(std::move(row));
      }
    }
  }
  return rows;
}

std::string forces_table_header() {
  return "| resolution | voxel | spacing | spacing/voxel | mode | poses | force error median | p95 | "
         "angle median (deg) | p95 | torque error median | largest step jump / median force |\n"
         "|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|\n";
}

std::string forces_table_row(const nlohmann::json& r) {
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "| %d | %.4g | %.4g | %.2f | %s | %zu | %.3f | %.3f | %.2f | %.2f | %.3f | %.3f (exact depths: "
      "%.3f) |\n",
      r["resolution"].get<int>(), r["voxel_size"].get<double>(), r["spacing"].get<double>(),
      r["spacing_over_voxel"].get<double>(), r["mode"].get<std::string>().c_str(), r["poses"].get<size_t>(),
      r["force_error_median"].get<double>(), r["force_error_p95"].get<double>(),
      r["angle_deg_median"].get<double>(), r["angle_deg_p95"].get<double>(),
      r["torque_error_median"].get<double>(), r["slide_jump_over_force"].get<double>(),
      r["reference_slide_jump_over_force"].get<double>());
  return buf;
}

}  // namespace voxshell::bench

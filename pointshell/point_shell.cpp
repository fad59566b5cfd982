// The point-shell pipeline as stages (point_shell.h): the usable faces, the spacing, the samples (one method
// per file), the coverage fill, the stored points and their error, the mass properties and the hierarchy.
#include "pointshell/point_shell.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/mesh_check.h"
#include "core/stage_timer.h"
#include "core/strings.h"
#include "pointshell/coverage.h"
#include "pointshell/mass_properties.h"
#include "pointshell/poisson_sampling.h"
#include "pointshell/sphere_hierarchy.h"
#include "pointshell/voxel_sampling.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/voxelize.h"
#include "voxshell/version.h"
#include "voxshell/vps_layout.h"

namespace voxshell {
namespace {

constexpr double kMaxPoints = 5e7;
// Surface voxels per unit of area / h^2, on average over orientations: between 1 (axis-aligned) and sqrt(3).
constexpr double kVoxelsPerArea = 1.5;

Status check_options(const TriangleMesh& input, const PointShellOptions& opt) {
  if (input.triangles.empty()) return Status{Code::kInvalidInput, "the mesh has no triangles"};
  if ((opt.spacing > 0) == (opt.points > 0) || !std::isfinite(opt.spacing))
    return Status{Code::kInvalidInput,
                  "give exactly one of spacing > 0 and points > 0, got spacing " +
                      format_number(opt.spacing) + " and points " + std::to_string(opt.points),
                  opt.points > 0 ? "points" : "spacing"};
  if (std::isnan(opt.density) || std::isnan(opt.mass) || opt.density < 0 || opt.mass < 0 ||
      !std::isfinite(opt.density) || !std::isfinite(opt.mass) || (opt.density > 0 && opt.mass > 0))
    return Status{Code::kInvalidInput,
                  "give at most one of density and mass, finite and positive, got density " +
                      format_number(opt.density) + " and mass " + format_number(opt.mass),
                  opt.mass != 0 ? "mass" : "density"};
  return Status::Ok();
}

// The mesh without its degenerate faces (no normal, no area): sampling works on the others.
StatusOr<TriangleMesh> usable_faces(const TriangleMesh& input, double* area) {
  TriangleMesh mesh;
  mesh.vertices = input.vertices;
  for (const auto& t : input.triangles)
    if (!is_degenerate(input.vertices[t[0]], input.vertices[t[1]], input.vertices[t[2]]))
      mesh.triangles.push_back(t);
  if (mesh.triangles.empty()) return Status{Code::kInvalidInput, "every triangle of the mesh is degenerate"};
  *area = 0;
  for (const auto& t : mesh.triangles)
    *area += 0.5 * norm(cross(mesh.vertices[t[1]] - mesh.vertices[t[0]],
                              mesh.vertices[t[2]] - mesh.vertices[t[0]]));
  return mesh;
}

// The spacing and the sample count, the one given and the other derived from the area.
Status spacing_and_count(const PointShellOptions& opt, double area, double* spacing, size_t* count) {
  *spacing = opt.spacing;
  *count = opt.points;
  // The count a spacing asks for, in double: a tiny spacing asks for more than a size_t holds.
  double wanted = double(*count);
  if (opt.method == VS_SAMPLING_POISSON) {
    if (*count == 0)
      wanted = std::ceil(2.0 * area / (std::sqrt(3.0) * *spacing * *spacing));
    else
      *spacing = poisson_spacing(area, double(*count));
  } else if (*spacing == 0) {
    *spacing = std::sqrt(kVoxelsPerArea * area / double(*count));
  }
  const double expected =
      opt.method == VS_SAMPLING_POISSON ? wanted : kVoxelsPerArea * area / (*spacing * *spacing);
  if (expected <= kMaxPoints && opt.method == VS_SAMPLING_POISSON) *count = size_t(wanted);
  if (!(expected <= kMaxPoints))
    return Status{Code::kTooLarge,
                  "the spacing asks for about " + format_number(expected) +
                      " points (at most 50 million): use a larger spacing or fewer points",
                  opt.points > 0 ? "points" : "spacing"};
  return Status::Ok();
}

// The largest distance from a stored (float) point to the mesh, in double.
double stored_surface_error(const TriangleMesh& mesh, const PointShellData& out,
                            const std::vector<SurfaceSample>& samples) {
  std::vector<Triangle> tris(mesh.triangles.size());
  for (size_t t = 0; t < tris.size(); ++t) {
    const auto& f = mesh.triangles[t];
    tris[t] = {mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]], uint32_t(t), false};
  }
  const TriangleBvh bvh(std::move(tris));
  std::atomic<uint64_t> worst{0};  // bits of a non-negative double: ordered like the values
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, samples.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
        double local_worst = 0;
        for (size_t i = r.begin(); i != r.end(); ++i) {
          const Vec3 p{out.points[i][0], out.points[i][1], out.points[i][2]};
          local_worst = std::max(local_worst, bvh.nearest(p, HUGE_VAL, samples[i].triangle).dist2);
        }
        uint64_t bits;
        std::memcpy(&bits, &local_worst, 8);
        uint64_t cur = worst.load();
        while (bits > cur && !worst.compare_exchange_weak(cur, bits)) {
        }
      });
  const uint64_t bits = worst.load();
  double w2;
  std::memcpy(&w2, &bits, 8);
  return std::sqrt(w2);
}

// Unit-density mass properties: exact from a closed mesh that encloses a volume, else (with a warning) from a
// winding-number voxelization at 96 voxels along the longest side.
StatusOr<MassProperties> unit_mass_properties(const TriangleMesh& input, bool closed, Warnings& warnings) {
  MassProperties unit;
  if (closed) unit = mesh_mass_properties(input.vertices, input.triangles);
  if (closed && unit.volume > 0) return unit;
  warnings.push_back({WarningCode::kMassFromVoxelization, closed ? 1u : 0u, 0,
                      closed ? "the mesh encloses no volume; mass properties come from its voxelization"
                             : "the mesh is not closed; mass properties come from its voxelization "
                               "(winding-number inside test), not from the surface"});
  VoxelizeOptions vo;
  vo.resolution = 96;
  vo.method = VS_METHOD_CHAMFER;
  vo.sign = SignMode::kWinding;
  vo.band_out = 0;
  vo.union_mode = UnionMode::kOff;
  ASSIGN_OR_RETURN(const VoxmapData vm, voxelize(input, vo));
  std::vector<Vec3> inside;
  const double h = vm.voxel_size;
  size_t v = 0;
  for (uint32_t k = 0; k < vm.dims[2]; ++k)
    for (uint32_t j = 0; j < vm.dims[1]; ++j)
      for (uint32_t i = 0; i < vm.dims[0]; ++i, ++v)
        if (vm.values[v] > 0) inside.push_back(vm.origin + Vec3{i + 0.5, j + 0.5, k + 0.5} * h);
  unit = voxel_mass_properties(inside, h);
  if (!(unit.volume > 0))
    return Status{Code::kInvalidInput, "the mesh encloses no volume: no mass properties"};
  return unit;
}

void set_mass_properties(const MassProperties& mp, PointShellData& out) {
  out.mass_from_closed_mesh = mp.from_closed_mesh;
  out.mass = mp.mass, out.volume = mp.volume, out.density = mp.density;
  out.center_of_mass = mp.center_of_mass;
  for (int a = 0; a < 3; ++a) {
    out.principal_moments[a] = mp.principal_moments[a];
    for (int c = 0; c < 3; ++c)
      out.inertia[a][c] = mp.inertia[a][c], out.principal_axes[a][c] = mp.principal_axes[a][c];
  }
}

// The build parameters the file records (JSON, formats/VPS_SPEC.md): what made it, to reproduce it.
std::string build_params(const PointShellOptions& opt, double spacing, double density,
                         const PointShellReport& rep, size_t triangles) {
  return nlohmann::ordered_json{{"tool", "voxshell " VS_VERSION_STRING},
                                {"method", sampling_name(opt.method)},
                                {"spacing", spacing},
                                {"points_requested", opt.points},
                                {"density", density},
                                {"seed", opt.seed},
                                {"sampled", rep.sampled},
                                {"added", rep.added},
                                {"triangles", triangles}}
      .dump();
}

}  // namespace

const char* sampling_name(vs_sampling m) {
  return m == VS_SAMPLING_VOXEL ? "voxel" : "poisson";
}

bool parse_sampling(const std::string& s, vs_sampling* m) {
  if (s == "voxel") return *m = VS_SAMPLING_VOXEL, true;
  if (s == "poisson") return *m = VS_SAMPLING_POISSON, true;
  return false;
}

StatusOr<PointShellData> build_point_shell(const TriangleMesh& input, const PointShellOptions& opt,
                                           PointShellReport* report) {
  PointShellReport local;
  PointShellReport& rep = report ? *report : local;
  StageTimer clock(&rep.stage_seconds);
  Progress progress(opt.progress);
  RETURN_IF_ERROR(check_options(input, opt));
  ASSIGN_OR_RETURN(const TriangleMesh mesh, usable_faces(input, &rep.area));
  const MeshCheck check = check_mesh(input, false);
  rep.closed = check.watertight;
  clock.lap("mesh check");

  double spacing = 0;
  size_t count = 0;
  RETURN_IF_ERROR(spacing_and_count(opt, rep.area, &spacing, &count));
  std::vector<SurfaceSample> samples;
  if (opt.method == VS_SAMPLING_VOXEL) {
    ASSIGN_OR_RETURN(samples, voxel_samples(mesh, spacing, progress));
  } else {
    ASSIGN_OR_RETURN(samples, poisson_samples(mesh, count, opt.seed, progress));
  }
  rep.sampled = samples.size();
  clock.lap("sampling");
  if (const uint64_t probes = coverage_probe_count(mesh, spacing); probes > kMaxCoverageProbes)
    return Status{Code::kTooLarge,
                  "the coverage check would take " + std::to_string(probes) + " probes (at most " +
                      std::to_string(kMaxCoverageProbes) +
                      "): the surface's area or its edges are far larger " + "than the spacing " +
                      format_number(spacing) +
                      " (a corrupt vertex far away?); give a larger spacing or fewer points"};
  const CoverageReport cov = ensure_coverage(mesh, spacing, samples, progress);
  if (progress.cancelled()) return Status{Code::kCancelled, "cancelled during the coverage check"};
  if (cov.too_many)
    return Status{Code::kTooLarge, "the coverage fill needed more than " + std::to_string(cov.too_many) +
                                       " points beyond the " + std::to_string(rep.sampled) +
                                       " sampled: triangles far longer than the spacing " +
                                       format_number(spacing) +
                                       " (a corrupt vertex far away?): check the mesh (voxshell check)"};
  rep.added = cov.added;
  rep.probes = cov.probes;
  rep.probe_gap = cov.probe_gap;
  rep.coverage_bound = cov.bound;
  clock.lap("coverage");
  if (samples.size() > VS_VPS_MAX_POINTS) return Status{Code::kTooLarge, "too many points for a .vps file"};

  PointShellData out;
  out.method = opt.method;
  out.spacing = spacing;
  out.coverage = cov.bound;
  out.source_hash = input.source_hash;
  const std::vector<Vec3> normals = inward_face_normals(mesh, check.signed_volume < 0);
  out.points.resize(samples.size());
  out.normals.resize(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    const Vec3 n = normals[samples[i].triangle];
    for (int a = 0; a < 3; ++a) out.points[i][a] = float(samples[i].p[a]), out.normals[i][a] = float(n[a]);
  }
  rep.surface_error = out.surface_error = stored_surface_error(mesh, out, samples);
  clock.lap("surface error");

  ASSIGN_OR_RETURN(const MassProperties unit, unit_mass_properties(input, rep.closed, rep.warnings));
  const double density = opt.density > 0 ? opt.density : opt.mass > 0 ? opt.mass / unit.volume : 1.0;
  if (opt.density == 0 && opt.mass == 0)
    rep.warnings.push_back({WarningCode::kDefaultDensity, 0, 0,
                            "neither a density nor a mass given: density 1, so the mass equals the volume in "
                            "mesh units"});
  set_mass_properties(with_density(unit, density), out);
  clock.lap("mass properties");

  out.nodes = build_sphere_hierarchy(out.points, out.normals);
  out.bbox_min = {HUGE_VAL, HUGE_VAL, HUGE_VAL};
  out.bbox_max = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto& p : out.points) {
    const Vec3 q{p[0], p[1], p[2]};
    out.bbox_min = vmin(out.bbox_min, q);
    out.bbox_max = vmax(out.bbox_max, q);
  }
  clock.lap("hierarchy");
  out.build_params = build_params(opt, spacing, density, rep, input.triangles.size());
  progress.finish();
  return out;
}

}  // namespace voxshell

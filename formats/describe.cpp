#include "formats/describe.h"

#include <cstdio>

#include "formats/voxmap_file.h"
#include "voxshell/vps_layout.h"

namespace voxshell {
namespace {

nlohmann::json vec3(const double* v) {
  return nlohmann::json{v[0], v[1], v[2]};
}

// The file's build parameters as JSON, or as the text they are when they do not parse.
nlohmann::json build_params(const char* text, uint32_t size) {
  const std::string s(text, size);
  const nlohmann::json j = nlohmann::json::parse(s, nullptr, false);
  return j.is_discarded() ? nlohmann::json(s) : j;
}

}  // namespace

std::string hex64(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)v);
  return buf;
}

nlohmann::json describe_mesh_check(const std::string& file, const TriangleMesh& mesh, const MeshCheck& c) {
  return {{"kind", "mesh"},
          {"file", file},
          {"triangles", c.triangles},
          {"vertices", c.vertices},
          {"polygons_triangulated", mesh.polygons_triangulated},
          {"bbox",
           {{"min", {c.bbox_min.x, c.bbox_min.y, c.bbox_min.z}},
            {"max", {c.bbox_max.x, c.bbox_max.y, c.bbox_max.z}}}},
          {"components", c.components},
          {"watertight", c.watertight},
          {"boundary_edges", c.boundary_edges},
          {"non_manifold_edges", c.non_manifold_edges},
          {"inconsistent_orientation_edges", c.inconsistent_edges},
          {"degenerate_triangles", c.degenerate_triangles},
          {"duplicate_triangles", c.duplicate_triangles},
          {"self_intersecting_pairs", c.self_intersecting_pairs},
          {"self_intersections_complete", c.self_intersections_complete},
          {"self_intersection_candidates", c.self_intersection_candidates},
          {"self_intersecting_triangles", c.self_intersecting_triangles},
          {"volume", c.watertight ? nlohmann::json(c.volume) : nlohmann::json(nullptr)}};
}

nlohmann::json describe_loop_stats(const vs_loop_stats& st) {
  return {{"ticks", st.ticks},
          {"misses", st.misses},
          {"overruns", st.overruns},
          {"dropped", st.dropped},
          {"tick_us",
           {{"p50", st.p50_tick_us},
            {"p99", st.p99_tick_us},
            {"p999", st.p999_tick_us},
            {"max", st.max_tick_us},
            {"mean", st.mean_tick_us}}},
          {"max_period_us", st.max_period_us},
          {"realtime_priority", st.realtime != 0}};
}

nlohmann::json describe_voxmap(const vs_voxmap& m, uint64_t file_bytes) {
  nlohmann::json j{{"kind", "voxmap"},
                   {"version", m.version},
                   {"dims", {m.dims[0], m.dims[1], m.dims[2]}},
                   {"origin", vec3(m.origin)},
                   {"voxel_size", m.voxel_size},
                   {"method", method_name(vs_method(m.method))},
                   {"sign", m.sign_mode == VS_SIGN_FLOOD ? "flood" : "winding"},
                   {"encoding", m.encoding == VS_ENCODING_F32 ? "f32" : "i16"}};
  if (m.encoding == VS_ENCODING_I16) j["value_scale"] = m.value_scale;
  j["band_in"] = m.band_in < 0 ? nlohmann::json(nullptr) : nlohmann::json(m.band_in);
  j["band_out"] = m.band_out;
  j["value_range"] = {m.value_min, m.value_max};
  j["counts"] = {{"exterior", m.counts[0]}, {"surface", m.counts[1]}, {"interior", m.counts[2]}};
  j["source_hash"] = hex64(m.source_hash);
  j["file_bytes"] = file_bytes;
  j["build_params"] = build_params(m.build_params, m.build_params_size);
  return j;
}

nlohmann::json describe_pointshell(const vs_pointshell& s, uint64_t file_bytes) {
  return {
      {"kind", "pointshell"},
      {"version", s.version},
      {"points", s.point_count},
      {"method", s.method == VS_SAMPLING_VOXEL ? "voxel" : "poisson"},
      {"spacing", s.spacing},
      {"coverage", s.coverage},
      {"surface_error", s.surface_error},
      {"bbox", {vec3(s.bbox_min), vec3(s.bbox_max)}},
      {"mass", s.mass},
      {"volume", s.volume},
      {"density", s.density},
      {"mass_from", s.flags & VS_VPS_FLAG_CLOSED_MESH ? "closed mesh" : "voxelization"},
      {"center_of_mass", vec3(s.center_of_mass)},
      {"inertia", {vec3(s.inertia[0]), vec3(s.inertia[1]), vec3(s.inertia[2])}},
      {"principal_moments", vec3(s.principal_moments)},
      {"principal_axes", {vec3(s.principal_axes[0]), vec3(s.principal_axes[1]), vec3(s.principal_axes[2])}},
      {"hierarchy_nodes", s.node_count},
      {"source_hash", hex64(s.source_hash)},
      {"file_bytes", file_bytes},
      {"build_params", build_params(s.build_params, s.build_params_size)}};
}

}  // namespace voxshell

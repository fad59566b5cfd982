#include "formats/pointshell_file.h"

#include <cstring>
#include <fstream>

#include "formats/atomic_file.h"
#include "formats/byte_writer.h"
#include "voxshell/vps_layout.h"

namespace voxshell {
namespace {

size_t align_up(size_t v) {
  return (v + VS_VPS_ALIGN - 1) / VS_VPS_ALIGN * VS_VPS_ALIGN;
}

}  // namespace

std::string encode_pointshell(const PointShellData& m) {
  const uint32_t n = uint32_t(m.points.size()), k = uint32_t(m.nodes.size());
  const uint32_t params = uint32_t(m.build_params.size());
  const size_t header_size = align_up(VS_VPS_FIXED_HEADER + params);
  const size_t points_off = header_size, normals_off = align_up(points_off + 12 * size_t(n)),
               nodes_off = align_up(normals_off + 12 * size_t(n));
  std::string s(nodes_off + size_t(k) * VS_VPS_NODE_SIZE, '\0');
  std::memcpy(&s[0], VS_VPS_MAGIC, 8);
  put_u32(s, VS_VPS_OFF_VERSION, VS_VPS_VERSION);
  put_u32(s, VS_VPS_OFF_HEADER_SIZE, uint32_t(header_size));
  put_u32(s, VS_VPS_OFF_POINT_COUNT, n);
  put_u32(s, VS_VPS_OFF_NODE_COUNT, k);
  put_u32(s, VS_VPS_OFF_METHOD, m.method);
  put_u32(s, VS_VPS_OFF_FLAGS, m.mass_from_closed_mesh ? VS_VPS_FLAG_CLOSED_MESH : 0u);
  put_f64(s, VS_VPS_OFF_SPACING, m.spacing);
  put_f64(s, VS_VPS_OFF_COVERAGE, m.coverage);
  put_f64(s, VS_VPS_OFF_SURFACE_ERROR, m.surface_error);
  for (int a = 0; a < 3; ++a) {
    put_f64(s, VS_VPS_OFF_BBOX_MIN + 8 * a, m.bbox_min[a]);
    put_f64(s, VS_VPS_OFF_BBOX_MAX + 8 * a, m.bbox_max[a]);
    put_f64(s, VS_VPS_OFF_CENTER_OF_MASS + 8 * a, m.center_of_mass[a]);
    put_f64(s, VS_VPS_OFF_PRINCIPAL_MOMENTS + 8 * a, m.principal_moments[a]);
    for (int c = 0; c < 3; ++c) {
      put_f64(s, VS_VPS_OFF_INERTIA + 8 * (3 * a + c), m.inertia[a][c]);
      put_f64(s, VS_VPS_OFF_PRINCIPAL_AXES + 8 * (3 * a + c), m.principal_axes[a][c]);
    }
  }
  put_f64(s, VS_VPS_OFF_MASS, m.mass);
  put_f64(s, VS_VPS_OFF_VOLUME, m.volume);
  put_f64(s, VS_VPS_OFF_DENSITY, m.density);
  put_u64(s, VS_VPS_OFF_SOURCE_HASH, m.source_hash);
  put_u64(s, VS_VPS_OFF_POINTS_OFFSET, points_off);
  put_u64(s, VS_VPS_OFF_NORMALS_OFFSET, normals_off);
  put_u64(s, VS_VPS_OFF_NODES_OFFSET, nodes_off);
  put_u32(s, VS_VPS_OFF_PARAMS_SIZE, params);
  std::memcpy(&s[VS_VPS_FIXED_HEADER], m.build_params.data(), params);
  for (uint32_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      put_f32(s, points_off + 12 * size_t(i) + 4 * a, m.points[i][a]);
      put_f32(s, normals_off + 12 * size_t(i) + 4 * a, m.normals[i][a]);
    }
  for (uint32_t i = 0; i < k; ++i) {
    const vs_pointshell_node& nd = m.nodes[i];
    const size_t o = nodes_off + size_t(i) * VS_VPS_NODE_SIZE;
    for (int a = 0; a < 3; ++a) put_f32(s, o + 4 * a, nd.center[a]);
    put_f32(s, o + 12, nd.radius);
    put_u32(s, o + 16, nd.first);
    put_u32(s, o + 20, nd.count);
    put_u32(s, o + 24, nd.first_child);
    put_u32(s, o + 28, nd.child_count);
    put_u32(s, o + 32, nd.representative);
  }
  const unsigned char* b = reinterpret_cast<const unsigned char*>(s.data());
  put_u64(s, VS_VPS_OFF_PAYLOAD_HASH, vs_xxh64(b + points_off, s.size() - points_off, 0));
  put_u64(s, VS_VPS_OFF_HEADER_HASH, vs_vps_header_hash(b, uint32_t(header_size)));
  return s;
}

Status write_pointshell(const PointShellData& shell, const std::string& path) {
  const std::string bytes = encode_pointshell(shell);
  return write_file_atomic(path, bytes.data(), bytes.size());
}

StatusOr<PointShellData> read_pointshell(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string bytes, read_file_bytes(path));
  vs_pointshell v;
  const vs_status st = vs_pointshell_open(bytes.data(), bytes.size(), VS_VERIFY_PAYLOAD, &v);
  if (st != VS_OK)
    return Status{Code::kInvalidInput,
                  path + ": " + vs_status_message(st) + " (not a valid .vps point shell)"};
  PointShellData m;
  m.method = vs_sampling(v.method);
  m.mass_from_closed_mesh = v.flags & VS_VPS_FLAG_CLOSED_MESH;
  m.spacing = v.spacing, m.coverage = v.coverage, m.surface_error = v.surface_error;
  m.mass = v.mass, m.volume = v.volume, m.density = v.density;
  for (int a = 0; a < 3; ++a) {
    m.bbox_min[a] = v.bbox_min[a], m.bbox_max[a] = v.bbox_max[a];
    m.center_of_mass[a] = v.center_of_mass[a];
    m.principal_moments[a] = v.principal_moments[a];
    for (int c = 0; c < 3; ++c)
      m.inertia[a][c] = v.inertia[a][c], m.principal_axes[a][c] = v.principal_axes[a][c];
  }
  m.source_hash = v.source_hash;
  m.build_params.assign(v.build_params, v.build_params_size);
  m.points.resize(v.point_count);
  m.normals.resize(v.point_count);
  std::memcpy(m.points.data(), v.points, 12 * size_t(v.point_count));
  std::memcpy(m.normals.data(), v.normals, 12 * size_t(v.point_count));
  m.nodes.assign(v.nodes, v.nodes + v.node_count);
  return m;
}

bool is_pointshell_file(const std::string& path) {
  const auto head = read_file_prefix(path, 8);
  return head.ok() && head->size() == 8 && std::memcmp(head->data(), VS_VPS_MAGIC, 8) == 0;
}

Status write_points_ply(const PointShellData& m, const std::string& path) {
  std::string s = "ply\nformat binary_little_endian 1.0\ncomment voxshell point shell: inward unit normals\n";
  s += "element vertex " + std::to_string(m.points.size()) + "\n";
  s += "property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty "
       "float nz\n";
  s += "end_header\n";
  const size_t head = s.size();
  s.resize(head + 24 * m.points.size());
  for (size_t i = 0; i < m.points.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      put_f32(s, head + 24 * i + 4 * a, m.points[i][a]);
      put_f32(s, head + 24 * i + 12 + 4 * a, m.normals[i][a]);
    }
  return write_file_atomic(path, s.data(), s.size());
}

}  // namespace voxshell

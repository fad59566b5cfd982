// Reader for the compact point-shell file (formats/VPS_SPEC.md). Every header field and every hierarchy index
// is checked before a view is handed out, so that a truncated, corrupt or hostile file yields a status and
// never an out-of-bounds read, a cycle or an infinite loop in a traversal.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "byte_order.h"
#include "voxshell/pointshell.h"
#include "voxshell/vps_layout.h"

namespace {

using voxshell::detail::rd_f64;
using voxshell::detail::rd_u32;
using voxshell::detail::rd_u64;
uint64_t header_hash(const unsigned char* b, uint32_t header_size) {
  return voxshell::detail::header_hash(b, header_size, VS_VPS_OFF_HEADER_HASH);
}

vs_status fail(vs_pointshell* out, vs_status s) {
  std::memset(out, 0, sizeof *out);
  return s;
}

bool little_endian() {
  const uint32_t one = 1;
  unsigned char c;
  std::memcpy(&c, &one, 1);
  return c == 1;
}

// A section of `bytes` at `offset`: inside the file, after the header, aligned.
bool section_ok(uint64_t offset, uint64_t bytes, uint32_t header_size, size_t size) {
  return offset >= header_size && offset % VS_VPS_ALIGN == 0 && offset <= size && bytes <= size - offset;
}

// The payload beyond the structure: points finite and inside the header's bounding box, unit normals (to
// 1e-3, far above the float rounding of a normalized vector and far below what changes a force), every
// hierarchy sphere bounding its points, the center of mass inside the box (grown by the spacing: the points
// sample the surface), and principal moments that a positive mass can have (each at most the sum of the
// other two). O(points x hierarchy depth).
vs_status check_payload(const vs_pointshell& s) {
  const uint64_t n = s.point_count;
  double diagonal2 = 0;
  for (int a = 0; a < 3; ++a) diagonal2 += (s.bbox_max[a] - s.bbox_min[a]) * (s.bbox_max[a] - s.bbox_min[a]);
  const double box_slack = 1e-6 * std::sqrt(diagonal2) + 1e-30;
  bool bad = false;
  for (uint64_t i = 0; i < n; ++i) {
    double len2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double p = s.points[3 * i + a], nn = s.normals[3 * i + a];
      bad |= !(p >= s.bbox_min[a] - box_slack && p <= s.bbox_max[a] + box_slack);
      len2 += nn * nn;
    }
    bad |= !(std::fabs(len2 - 1) <= 2e-3);
  }
  if (bad) return VS_ERR_BAD_PAYLOAD;
  for (uint32_t k = 0; k < s.node_count; ++k) {
    const vs_pointshell_node& nd = s.nodes[k];
    const double r = double(nd.radius) * (1 + 1e-6) + 1e-30;
    for (uint64_t i = nd.first; i < uint64_t(nd.first) + nd.count; ++i) {
      double d2 = 0;
      for (int a = 0; a < 3; ++a) {
        const double d = double(s.points[3 * i + a]) - nd.center[a];
        d2 += d * d;
      }
      bad |= !(d2 <= r * r);
    }
  }
  if (bad) return VS_ERR_BAD_PAYLOAD;
  for (int a = 0; a < 3; ++a) {
    const double grow = s.spacing + box_slack, c = s.center_of_mass[a];
    const double m0 = s.principal_moments[a], m1 = s.principal_moments[(a + 1) % 3],
                 m2 = s.principal_moments[(a + 2) % 3];
    if (!(c >= s.bbox_min[a] - grow && c <= s.bbox_max[a] + grow) || !(m0 <= (m1 + m2) * (1 + 1e-6)))
      return VS_ERR_BAD_PAYLOAD;
  }
  return VS_OK;
}

}  // namespace

extern "C" {

uint64_t vs_vps_header_hash(const unsigned char* header, uint32_t header_size) {
  return header_hash(header, header_size);
}

vs_status vs_pointshell_open(const void* data, size_t size, uint32_t flags, vs_pointshell* out) {
  if (!out) return VS_ERR_INVALID_ARGUMENT;
  if (!data || reinterpret_cast<uintptr_t>(data) % 4 != 0 || !little_endian())
    return fail(out, VS_ERR_INVALID_ARGUMENT);
  const unsigned char* b = static_cast<const unsigned char*>(data);
  if (size < 8) return fail(out, VS_ERR_TRUNCATED);
  if (std::memcmp(b, VS_VPS_MAGIC, 8) != 0) return fail(out, VS_ERR_BAD_MAGIC);
  if (size < VS_VPS_FIXED_HEADER) return fail(out, VS_ERR_TRUNCATED);
  const uint32_t version = rd_u32(b + VS_VPS_OFF_VERSION);
  if (version == 0) return fail(out, VS_ERR_BAD_HEADER);
  if (version > VS_VPS_VERSION) return fail(out, VS_ERR_UNSUPPORTED_VERSION);
  const uint32_t header_size = rd_u32(b + VS_VPS_OFF_HEADER_SIZE);
  if (header_size < VS_VPS_FIXED_HEADER || header_size % VS_VPS_ALIGN) return fail(out, VS_ERR_BAD_HEADER);
  if (header_size > size) return fail(out, VS_ERR_TRUNCATED);
  if (header_hash(b, header_size) != rd_u64(b + VS_VPS_OFF_HEADER_HASH))
    return fail(out, VS_ERR_HEADER_CHECKSUM);

  vs_pointshell s;
  std::memset(&s, 0, sizeof s);
  s.version = version;
  s.point_count = rd_u32(b + VS_VPS_OFF_POINT_COUNT);
  s.node_count = rd_u32(b + VS_VPS_OFF_NODE_COUNT);
  s.method = rd_u32(b + VS_VPS_OFF_METHOD);
  s.flags = rd_u32(b + VS_VPS_OFF_FLAGS);
  if (s.point_count == 0 || s.point_count > VS_VPS_MAX_POINTS || s.node_count == 0 ||
      s.node_count > s.point_count || s.method > VS_SAMPLING_POISSON ||
      (s.flags & ~uint32_t(VS_VPS_FLAG_CLOSED_MESH)))
    return fail(out, VS_ERR_BAD_HEADER);
  s.spacing = rd_f64(b + VS_VPS_OFF_SPACING);
  s.coverage = rd_f64(b + VS_VPS_OFF_COVERAGE);
  s.surface_error = rd_f64(b + VS_VPS_OFF_SURFACE_ERROR);
  s.mass = rd_f64(b + VS_VPS_OFF_MASS);
  s.volume = rd_f64(b + VS_VPS_OFF_VOLUME);
  s.density = rd_f64(b + VS_VPS_OFF_DENSITY);
  bool finite = std::isfinite(s.spacing) && s.spacing > 0 && std::isfinite(s.coverage) && s.coverage >= 0 &&
                std::isfinite(s.surface_error) && s.surface_error >= 0 && std::isfinite(s.mass) &&
                s.mass > 0 && std::isfinite(s.volume) && s.volume > 0 && std::isfinite(s.density) &&
                s.density > 0;
  for (int a = 0; a < 3; ++a) {
    s.bbox_min[a] = rd_f64(b + VS_VPS_OFF_BBOX_MIN + 8 * a);
    s.bbox_max[a] = rd_f64(b + VS_VPS_OFF_BBOX_MAX + 8 * a);
    s.center_of_mass[a] = rd_f64(b + VS_VPS_OFF_CENTER_OF_MASS + 8 * a);
    s.principal_moments[a] = rd_f64(b + VS_VPS_OFF_PRINCIPAL_MOMENTS + 8 * a);
    finite = finite && std::isfinite(s.bbox_min[a]) && std::isfinite(s.bbox_max[a]) &&
             s.bbox_min[a] <= s.bbox_max[a] && std::isfinite(s.center_of_mass[a]) &&
             std::isfinite(s.principal_moments[a]) && s.principal_moments[a] >= 0;
    for (int c = 0; c < 3; ++c) {
      s.inertia[a][c] = rd_f64(b + VS_VPS_OFF_INERTIA + 8 * (3 * a + c));
      s.principal_axes[a][c] = rd_f64(b + VS_VPS_OFF_PRINCIPAL_AXES + 8 * (3 * a + c));
      finite = finite && std::isfinite(s.inertia[a][c]) && std::isfinite(s.principal_axes[a][c]);
    }
  }
  if (!finite) return fail(out, VS_ERR_BAD_HEADER);
  s.source_hash = rd_u64(b + VS_VPS_OFF_SOURCE_HASH);
  s.build_params_size = rd_u32(b + VS_VPS_OFF_PARAMS_SIZE);
  if (s.build_params_size > header_size - VS_VPS_FIXED_HEADER) return fail(out, VS_ERR_BAD_HEADER);
  s.build_params = reinterpret_cast<const char*>(b + VS_VPS_FIXED_HEADER);

  const uint64_t vec_bytes = uint64_t(s.point_count) * 12,
                 node_bytes = uint64_t(s.node_count) * VS_VPS_NODE_SIZE;
  const uint64_t points_off = rd_u64(b + VS_VPS_OFF_POINTS_OFFSET),
                 normals_off = rd_u64(b + VS_VPS_OFF_NORMALS_OFFSET),
                 nodes_off = rd_u64(b + VS_VPS_OFF_NODES_OFFSET);
  if (points_off < header_size || normals_off < points_off + vec_bytes || nodes_off < normals_off + vec_bytes)
    return fail(out, points_off > size || normals_off > size || nodes_off > size ? VS_ERR_TRUNCATED
                                                                                 : VS_ERR_BAD_HEADER);
  if (!section_ok(points_off, vec_bytes, header_size, size) ||
      !section_ok(normals_off, vec_bytes, header_size, size) ||
      !section_ok(nodes_off, node_bytes, header_size, size))
    return fail(out, nodes_off + node_bytes > size ? VS_ERR_TRUNCATED : VS_ERR_BAD_HEADER);
  s.points = reinterpret_cast<const float*>(b + points_off);
  s.normals = reinterpret_cast<const float*>(b + normals_off);
  s.nodes = reinterpret_cast<const vs_pointshell_node*>(b + nodes_off);

  // The hierarchy: the root covers every point; children come after their parent and tile its range in order;
  // parents claim their children in node order, each the next unclaimed run (breadth-first layout), so every
  // node but the root is exactly one node's child and a traversal visits each node once.
  uint64_t next_unclaimed = 1;
  for (uint32_t i = 0; i < s.node_count; ++i) {
    vs_pointshell_node n;
    std::memcpy(&n, b + nodes_off + uint64_t(i) * VS_VPS_NODE_SIZE, sizeof n);
    const bool sphere_ok = std::isfinite(n.center[0]) && std::isfinite(n.center[1]) &&
                           std::isfinite(n.center[2]) && std::isfinite(n.radius) && n.radius >= 0;
    if (!sphere_ok || n.count == 0 || n.first > s.point_count || n.count > s.point_count - n.first ||
        n.representative < n.first || n.representative - n.first >= n.count ||
        n.reserved[0] | n.reserved[1] | n.reserved[2])
      return fail(out, VS_ERR_BAD_HEADER);
    if (i == 0 && (n.first != 0 || n.count != s.point_count)) return fail(out, VS_ERR_BAD_HEADER);
    if (n.child_count == 0) continue;
    if (n.first_child <= i || n.first_child != next_unclaimed || n.child_count > s.node_count - n.first_child)
      return fail(out, VS_ERR_BAD_HEADER);
    uint64_t next = n.first;
    for (uint32_t c = 0; c < n.child_count; ++c) {
      vs_pointshell_node k;
      std::memcpy(&k, b + nodes_off + uint64_t(n.first_child + c) * VS_VPS_NODE_SIZE, sizeof k);
      if (k.first != next) return fail(out, VS_ERR_BAD_HEADER);
      next += k.count;
    }
    if (next != uint64_t(n.first) + n.count) return fail(out, VS_ERR_BAD_HEADER);
    next_unclaimed += n.child_count;
  }
  if (next_unclaimed != s.node_count) return fail(out, VS_ERR_BAD_HEADER);

  if (flags & VS_VERIFY_PAYLOAD) {
    const uint64_t end = nodes_off + node_bytes;
    if (vs_xxh64(b + points_off, size_t(end - points_off), 0) != rd_u64(b + VS_VPS_OFF_PAYLOAD_HASH))
      return fail(out, VS_ERR_PAYLOAD_CHECKSUM);
  }
  // A checksum proves integrity, not sanity: what the kernels rely on is checked whatever the flags.
  if (const vs_status st = check_payload(s); st != VS_OK) return fail(out, st);
  *out = s;
  return VS_OK;
}

}  // extern "C"

extern "C" size_t vs_pointshell_blocks_size(const vs_pointshell* shell) {
  if (!shell) return 0;
  return (size_t(shell->point_count) + 15) / 16 * sizeof(vs_pointshell_block) + 64;
}

extern "C" vs_status vs_pointshell_attach_blocks(vs_pointshell* shell, void* memory, size_t size) {
  if (!shell || !memory || !shell->points || !shell->normals || size < vs_pointshell_blocks_size(shell))
    return VS_ERR_INVALID_ARGUMENT;
  // Points and normals as read without VS_VERIFY_PAYLOAD may be anything: only what 16 bits can hold.
  for (uint32_t i = 0; i < shell->point_count; ++i)
    for (int a = 0; a < 3; ++a) {
      const double q = double(shell->points[3 * size_t(i) + a]) - shell->center_of_mass[a];
      if (!(std::fabs(q) < 1e30) || !(std::fabs(shell->normals[3 * size_t(i) + a]) <= 1.0f + 1e-3f))
        return VS_ERR_INVALID_ARGUMENT;
    }
  const uint32_t count = (shell->point_count + 15) / 16;
  auto* blocks = reinterpret_cast<vs_pointshell_block*>((reinterpret_cast<uintptr_t>(memory) + 63) / 64 * 64);
  for (uint32_t k = 0; k < count; ++k) {
    vs_pointshell_block& bk = blocks[k];
    std::memset(&bk, 0, sizeof bk);
    const uint32_t first = 16 * k, n = std::min<uint32_t>(16, shell->point_count - first);
    double q[16][3], lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (uint32_t l = 0; l < n; ++l)
      for (int a = 0; a < 3; ++a) {
        q[l][a] = double(shell->points[3 * size_t(first + l) + a]) - shell->center_of_mass[a];
        lo[a] = std::min(lo[a], q[l][a]), hi[a] = std::max(hi[a], q[l][a]);
      }
    // The float origin and scale as the kernel will use them; the scale rounded up so that every point fits.
    double half = 0;
    for (int a = 0; a < 3; ++a) {
      bk.origin[a] = float(0.5 * (lo[a] + hi[a]));
      half = std::max({half, hi[a] - double(bk.origin[a]), double(bk.origin[a]) - lo[a]});
    }
    bk.scale = float(half / 32767);
    if (double(bk.scale) * 32767 < half) bk.scale = std::nextafter(bk.scale, HUGE_VALF);
    for (uint32_t l = 0; l < n; ++l)
      for (int a = 0; a < 3; ++a) {
        const double t = bk.scale > 0 ? (q[l][a] - double(bk.origin[a])) / double(bk.scale) : 0;
        bk.q16[a][l] = int16_t(std::clamp(std::lround(t), -32767L, 32767L));
        const double nn = double(shell->normals[3 * size_t(first + l) + a]) * 32767;
        bk.n16[a][l] = int16_t(std::clamp(std::lround(nn), -32767L, 32767L));
      }
  }
  shell->blocks = blocks;
  shell->block_count = count;
  return VS_OK;
}

extern "C" uint32_t vs_pointshell_subtrees(const vs_pointshell* shell, uint32_t at_least, uint32_t* nodes,
                                           uint32_t capacity) {
  if (!shell || !shell->nodes || shell->node_count == 0) return 0;
  constexpr int kDepths = 64;
  // Per depth: the clusters there, and the leaves there (members of every deeper cut).
  uint64_t at[kDepths] = {}, leaves[kDepths] = {};
  struct Entry {
    uint32_t node, depth;
  };
  auto walk = [&](auto&& visit) {
    Entry stack[kDepths * 4 + 4];
    int top = 0;
    stack[top++] = {0, 0};
    while (top > 0) {
      const Entry e = stack[--top];
      const vs_pointshell_node& nd = shell->nodes[e.node];
      const bool leaf = nd.child_count == 0 || e.depth + 1 >= uint32_t(kDepths) ||
                        top + int(nd.child_count) > int(sizeof stack / sizeof stack[0]);
      if (!visit(e.node, e.depth, leaf) || leaf) continue;
      for (uint32_t c = nd.child_count; c-- > 0;) stack[top++] = {nd.first_child + c, e.depth + 1};
    }
  };
  walk([&](uint32_t, uint32_t d, bool leaf) {
    ++at[d];
    leaves[d] += leaf;
    return true;
  });
  uint32_t cut = 0;
  uint64_t above = 0, members = 1;
  for (uint32_t d = 0; d < uint32_t(kDepths) && at[d]; ++d) {
    cut = d;
    members = at[d] + above;
    if (members >= at_least) break;
    above += leaves[d];
  }
  uint32_t n = 0;
  walk([&](uint32_t node, uint32_t d, bool leaf) {
    if (d == cut || leaf) {
      if (n < capacity) nodes[n] = node;
      ++n;
      return false;  // a member: not below it
    }
    return true;
  });
  return n;
}

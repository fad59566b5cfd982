// Voxmap-PointShell contact forces of one shell against one voxmap (voxshell/contact.h): a depth-first walk of
// the shell's sphere hierarchy that skips clusters clear of the obstacle, then the per-point force of McNeely et
// al. (1999) with the tangent-plane depth correction, or trilinear depth.
#include "voxshell/contact.h"

#include <cmath>
#include <cstring>

#include "quaternion.h"

namespace {

struct Rotation {
  double m[3][3];
  void apply(const double v[3], double out[3]) const {
    for (int r = 0; r < 3; ++r) out[r] = m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2];
  }
};

bool rotation_of(const double q_in[4], Rotation& R) {
  double q[4];
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(q_in[i])) return false;
  if (!voxshell::detail::qunit(q_in, q)) return false;
  voxshell::detail::qmatrix(q, R.m);
  return true;
}

// The voxmap's values, read in place.
struct Map {
  const vs_voxmap* v;
  bool f32;
  double inv_h, h;
  float value(uint64_t index) const {
    if (f32) {
      float f;
      std::memcpy(&f, v->values + 4 * index, 4);
      return f;
    }
    int16_t s;
    std::memcpy(&s, v->values + 2 * index, 2);
    return float(s * v->value_scale);
  }
  // Voxel holding p; false outside the grid.
  bool voxel(const double p[3], uint32_t ijk[3]) const {
    for (int a = 0; a < 3; ++a) {
      const double u = (p[a] - v->origin[a]) * inv_h;
      if (!(u >= 0 && u < double(v->dims[a]))) return false;  // also false for NaN
      ijk[a] = uint32_t(u);
    }
    return true;
  }
  uint64_t index(const uint32_t ijk[3]) const {
    return ijk[0] + uint64_t(v->dims[0]) * (ijk[1] + uint64_t(v->dims[1]) * ijk[2]);
  }
  // Trilinear depth between voxel centres, clamped to the outermost centres; the far-exterior value outside the
  // grid (as vs_voxmap_sample_trilinear, inlined).
  double trilinear(const double p[3]) const {
    uint64_t base = 0, step[3];
    double t[3];
    const uint64_t stride[3] = {1, v->dims[0], uint64_t(v->dims[0]) * v->dims[1]};
    for (int a = 0; a < 3; ++a) {
      const double u = (p[a] - v->origin[a]) * inv_h;
      if (!(u >= 0.0 && u <= double(v->dims[a]))) return v->value_min;
      const uint32_t n = v->dims[a];
      double c = u - 0.5;
      c = c < 0 ? 0 : (c > double(n - 1) ? double(n - 1) : c);
      uint32_t f = uint32_t(c);
      if (f + 1 >= n) f = n > 1 ? n - 2 : 0;
      t[a] = c - double(f);
      base += f * stride[a];
      step[a] = n > 1 ? stride[a] : 0;
    }
    const double v000 = value(base), v100 = value(base + step[0]), v010 = value(base + step[1]),
                 v110 = value(base + step[0] + step[1]), v001 = value(base + step[2]),
                 v101 = value(base + step[0] + step[2]), v011 = value(base + step[1] + step[2]),
                 v111 = value(base + step[0] + step[1] + step[2]);
    const double x00 = v000 + (v100 - v000) * t[0], x10 = v010 + (v110 - v010) * t[0];
    const double x01 = v001 + (v101 - v001) * t[0], x11 = v011 + (v111 - v011) * t[0];
    const double y0 = x00 + (x10 - x00) * t[1], y1 = x01 + (x11 - x01) * t[1];
    return y0 + (y1 - y0) * t[2];
  }
  // Distance from p to the grid's box (0 inside).
  double outside(const double p[3]) const {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double lo = v->origin[a], hi = v->origin[a] + double(v->dims[a]) * h;
      const double d = p[a] < lo ? lo - p[a] : (p[a] > hi ? p[a] - hi : 0);
      d2 += d * d;
    }
    return std::sqrt(d2);
  }
};

struct Accumulator {
  double force[3] = {0, 0, 0}, torque[3] = {0, 0, 0}, max_depth = 0;
  uint32_t contacts = 0, evaluated = 0, skipped = 0;
};

}  // namespace

extern "C" vs_status vs_contact_pair(const vs_voxmap* map, const vs_pointshell* shell, const vs_pose* pose,
                                     const vs_contact_params* params, vs_contact_result* out) {
  if (!out) return VS_ERR_INVALID_ARGUMENT;
  std::memset(out, 0, sizeof *out);
  if (!map || !shell || !pose || !params || !map->values || !shell->points || !shell->normals || !shell->nodes)
    return VS_ERR_INVALID_ARGUMENT;
  if (!std::isfinite(params->stiffness) || params->stiffness < 0 || params->depth_mode > VS_DEPTH_TRILINEAR)
    return VS_ERR_INVALID_ARGUMENT;
  Rotation R;
  if (!rotation_of(pose->q, R) || !std::isfinite(pose->p[0]) || !std::isfinite(pose->p[1]) || !std::isfinite(pose->p[2]))
    return VS_ERR_INVALID_ARGUMENT;

  const Map m{map, map->encoding == VS_ENCODING_F32, 1 / map->voxel_size, map->voxel_size};
  const double k = params->stiffness;
  const bool trilinear = params->depth_mode == VS_DEPTH_TRILINEAR;
  const float far = float(map->value_min);
  double com[3];
  R.apply(shell->center_of_mass, com);
  for (int a = 0; a < 3; ++a) com[a] += pose->p[a];
  // Stored distances may overstate the true one: chamfer by up to 10.6 %, edt by up to sqrt(3) voxels; a nearest
  // lookup reads a centre up to sqrt(3)/2 voxels from the query.
  const bool exact = map->method == VS_METHOD_EXACT;
  const double lookup_slack = std::sqrt(3.0) * m.h + (exact ? 0.0 : 2.0 * m.h);
  const double relative_slack = exact ? 0.0 : 0.11;

  Accumulator acc;
  auto point = [&](uint32_t i) {
    const float* P = shell->points + 3 * uint64_t(i);
    const float* N = shell->normals + 3 * uint64_t(i);
    const double pl[3] = {P[0], P[1], P[2]}, nl[3] = {N[0], N[1], N[2]};
    double p[3], n[3];
    R.apply(pl, p);
    R.apply(nl, n);
    for (int a = 0; a < 3; ++a) p[a] += pose->p[a];
    double d;
    if (trilinear) {
      d = m.trilinear(p);
      if (!(d > far)) return;
    } else {
      uint32_t ijk[3];
      if (!m.voxel(p, ijk)) return;
      const float v = m.value(m.index(ijk));
      if (!(v > far)) return;
      d = v;
      for (int a = 0; a < 3; ++a) d += (map->origin[a] + (ijk[a] + 0.5) * m.h - p[a]) * n[a];
    }
    ++acc.evaluated;
    if (!(d > 0)) return;
    ++acc.contacts;
    if (d > acc.max_depth) acc.max_depth = d;
    const double f[3] = {k * d * n[0], k * d * n[1], k * d * n[2]};
    const double l[3] = {p[0] - com[0], p[1] - com[1], p[2] - com[2]};
    for (int a = 0; a < 3; ++a) acc.force[a] += f[a];
    acc.torque[0] += l[1] * f[2] - l[2] * f[1];
    acc.torque[1] += l[2] * f[0] - l[0] * f[2];
    acc.torque[2] += l[0] * f[1] - l[1] * f[0];
  };
  // A cluster is clear of the obstacle when its sphere misses the grid, or when the depth at its centre is more
  // negative than its radius plus the lookup's slack (signed distance is 1-Lipschitz).
  auto clear = [&](const vs_pointshell_node& nd) {
    const double cl[3] = {nd.centre[0], nd.centre[1], nd.centre[2]};
    double c[3];
    R.apply(cl, c);
    for (int a = 0; a < 3; ++a) c[a] += pose->p[a];
    if (m.outside(c) > nd.radius) return true;
    uint32_t ijk[3];
    if (!m.voxel(c, ijk)) return false;
    const double v = m.value(m.index(ijk));
    return -v * (1 - relative_slack) >= double(nd.radius) + lookup_slack;
  };

  uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const vs_pointshell_node& nd = shell->nodes[stack[--top]];
    // Leaves are evaluated without a test: one costs about as much as a few points.
    if ((nd.child_count != 0 || top == 0) && clear(nd)) {
      ++acc.skipped;
      continue;
    }
    // A leaf, or a hierarchy deeper than the stack (a hostile file): its points one by one.
    if (nd.child_count == 0 || top + int(nd.child_count) > 64) {
      for (uint32_t i = nd.first; i < nd.first + nd.count; ++i) point(i);
      continue;
    }
    for (uint32_t c = nd.child_count; c-- > 0;) stack[top++] = nd.first_child + c;
  }

  for (int a = 0; a < 3; ++a) out->force[a] = acc.force[a], out->torque[a] = acc.torque[a];
  out->max_depth = acc.max_depth;
  out->contacts = acc.contacts;
  out->evaluated = acc.evaluated;
  out->skipped_clusters = acc.skipped;
  return VS_OK;
}

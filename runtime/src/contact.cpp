// Voxmap-PointShell contact forces of one shell against one voxmap (voxshell/contact.h): a depth-first walk
// of the shell's sphere hierarchy that skips clusters clear of the obstacle, then the per-point force of
// McNeely et al. (1999) with the tangent-plane depth correction, or trilinear depth.
#include "voxshell/contact.h"

#include <cfloat>
#include <cmath>
#include <cstring>

#include "brick_layout.h"
#include "contact_kernel.h"
#include "quaternion.h"

namespace {

// Clusters of at most this many points are evaluated without a culling test (also with the voxmap's
// clearance: testing smaller ones cost more than it saved, 103k points of spot against fandisk).
constexpr uint32_t kUntestedPoints = 64;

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
  float value(uint64_t index) const { return voxshell::detail::stored_value(*v, index); }
  // The voxel nearest p: its own inside the grid, else the grid's voxel closest to it; false for NaN.
  bool nearest_voxel(const double p[3], uint32_t ijk[3]) const {
    for (int a = 0; a < 3; ++a) {
      const double u = (p[a] - v->origin[a]) * inv_h;
      if (!(u == u)) return false;
      ijk[a] = u < 1 ? 0 : (u >= double(v->dims[a]) ? v->dims[a] - 1 : uint32_t(u));
    }
    return true;
  }
  uint64_t index(const uint32_t ijk[3]) const {
    return ijk[0] + uint64_t(v->dims[0]) * (ijk[1] + uint64_t(v->dims[1]) * ijk[2]);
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

// The widest SIMD kernel the process runs (null: none), chosen once while the library loads, so that no
// tick pays for the choice.
const voxshell::detail::ContactRangeFn g_simd = voxshell::detail::contact_range_avx512();

voxshell::detail::ContactRangeFn kernel_for(const vs_voxmap* map, uint32_t requested) {
  // The SIMD kernel indexes voxels with 32-bit integers, and bricks as bricks_indexable() says.
  if (requested != VS_KERNEL_SCALAR && g_simd && map->voxel_count < (uint64_t(1) << 31) &&
      (!map->bricks || voxshell::detail::bricks_indexable(*map, map->bricks_encoding)))
    return g_simd;
  return &voxshell::detail::contact_range_scalar;
}

}  // namespace

extern "C" vs_status vs_contact_pair(const vs_voxmap* map, const vs_pointshell* shell, const vs_pose* pose,
                                     const vs_contact_params* params, vs_contact_result* out) {
  return vs_contact_subtree(map, shell, 0, pose, params, out);
}

namespace {

bool valid_args(const vs_voxmap* map, const vs_pointshell* shell, uint32_t node, const vs_pose* pose,
                const vs_contact_params* params) {
  return map && shell && pose && params && map->values && shell->points && shell->normals && shell->nodes &&
         node < shell->node_count && std::isfinite(params->stiffness) && params->stiffness >= 0 &&
         params->depth_mode <= VS_DEPTH_TRILINEAR && !(params->flags & ~uint32_t(VS_CONTACT_REVERSE)) &&
         params->kernel <= VS_KERNEL_SIMD && std::isfinite(pose->p[0]) && std::isfinite(pose->p[1]) &&
         std::isfinite(pose->p[2]);
}

enum Verdict { kStraddles, kClear, kInside };

// The hierarchy's depths a walk can hold, and its counts per depth for the budget's cut.
constexpr int kStack = 64;
struct DepthCounts {
  uint32_t nodes[kStack] = {}, run_points[kStack] = {};
};

// The deepest cut whose clusters and shallower runs fit the budget; kStack (none) if everything fits.
uint32_t cut_for(const DepthCounts& at, uint32_t budget) {
  uint64_t full = 0;
  for (int d = 0; d < kStack; ++d) full += at.run_points[d];
  if (full <= budget) return kStack;
  uint32_t cut = 0;
  uint64_t runs_above = 0;
  for (uint32_t d = 0; d < uint32_t(kStack); ++d) {
    if (at.nodes[d] == 0 || runs_above + at.nodes[d] > budget) break;
    cut = d;
    runs_above += at.run_points[d];
  }
  return cut;
}

// One evaluation of a subtree: the frame the kernel reads, the culling test, and the runs of points the walk
// hands the kernel.
struct Walk {
  const vs_voxmap* map;
  const vs_pointshell* shell;
  const vs_pose* pose;
  Rotation R;
  Map m;
  voxshell::detail::ContactFrame frame;
  voxshell::detail::ContactRangeFn kernel;
  uint64_t cells[3];
  double lookup_slack, relative_slack;
  bool reverse;
  voxshell::detail::ContactSums sums;
  uint32_t skipped = 0, represented = 0;
  // Points of the clusters that need them, in runs: sibling clusters hold adjacent ranges, which the kernel
  // takes in one go (met in the order of the walk: the next range starts where the run ends, or in reverse
  // ends where it starts).
  uint32_t run_first = 0, run_end = 0;

  Walk(const vs_voxmap* map_, const vs_pointshell* shell_, const vs_pose* pose_, const Rotation& R_,
       const vs_contact_params& params)
      : map(map_),
        shell(shell_),
        pose(pose_),
        R(R_),
        m{map_, map_->encoding == VS_ENCODING_F32, 1 / map_->voxel_size, map_->voxel_size} {
    frame.map = map;
    frame.trilinear = params.depth_mode == VS_DEPTH_TRILINEAR;
    reverse = params.flags & VS_CONTACT_REVERSE;
    frame.reverse = reverse;
    frame.far = voxshell::detail::far_as_read(*map);
    double com[3];
    R.apply(shell->center_of_mass, com);
    for (int a = 0; a < 3; ++a) {
      com[a] += pose->p[a];
      frame.c_local[a] = shell->center_of_mass[a];
      frame.b[a] = (com[a] - map->origin[a]) * m.inv_h;
      for (int c = 0; c < 3; ++c) frame.R[a][c] = R.m[a][c], frame.A[a][c] = R.m[a][c] * m.inv_h;
    }
    // Stored distances may overstate the true one: chamfer by up to 10.6 %, edt by up to sqrt(3) voxels; a
    // nearest lookup reads a center up to sqrt(3)/2 voxels from the query.
    const bool exact = map->method == VS_METHOD_EXACT;
    lookup_slack = std::sqrt(3.0) * m.h + (exact ? 0.0 : 2.0 * m.h);
    relative_slack = exact ? 0.0 : 0.11;
    kernel = kernel_for(map, params.kernel);
    voxshell::detail::clearance_counts(*map, cells);
  }

  void take(uint32_t first, uint32_t count) {
    if (run_end > run_first && (reverse ? first + count == run_first : first == run_end)) {
      (reverse ? run_first : run_end) = reverse ? first : run_end + count;
      return;
    }
    flush();
    run_first = first, run_end = first + count;
  }
  void flush() {
    if (run_end > run_first) kernel(frame, *shell, run_first, run_end - run_first, sums);
    run_first = run_end = 0;
  }

  // A cluster is clear of the obstacle when its sphere misses the grid, when the voxmap's clearance keeps
  // every voxel its points can read in the far exterior, or when the depth at its center is more negative
  // than its radius plus the lookup's slack (signed distance is 1-Lipschitz). It is inside when that depth is
  // more positive than the same margin: then no cluster under it can be clear, and its points are taken in
  // one run without testing any of them. A center outside the grid is tested at the grid's point nearest it:
  // the points of the sphere inside the grid (the only ones that count) are as close to that point.
  Verdict classify(const vs_pointshell_node& nd) const {
    const double cl[3] = {nd.center[0], nd.center[1], nd.center[2]};
    double c[3];
    R.apply(cl, c);
    for (int a = 0; a < 3; ++a) c[a] += pose->p[a];
    if (m.outside(c) > nd.radius) return kClear;
    uint32_t ijk[3];
    if (!m.nearest_voxel(c, ijk)) return kStraddles;
    if (map->clearance) {
      // Every cell fewer than `reach` cells away (chessboard) is far exterior. A point within r of c reads
      // voxels within r + 1.5 voxels of it (trilinear), in cells at most (r / h + 1.5) / cell + 1 away: all
      // far when that is below reach (2 voxels for the rounding).
      const uint32_t reach = map->clearance[voxshell::detail::clearance_cell(cells, ijk[0], ijk[1], ijk[2])];
      if (reach >= 2 && double(reach - 1) * VS_CLEARANCE_CELL * m.h > double(nd.radius) + 2 * m.h)
        return kClear;
    }
    const double v = m.value(m.index(ijk)) * (1 - relative_slack), margin = double(nd.radius) + lookup_slack;
    return -v >= margin ? kClear : (v >= margin ? kInside : kStraddles);
  }

  // The walk, depth first from `node`. With `counts`, a budget's first pass: it only counts what each cut
  // depth would cost. Else the evaluating pass, which represents every cluster reached at depth `cut` by its
  // representative point, weighted by its count.
  void walk(uint32_t node, uint32_t budget, uint32_t cut, DepthCounts* counts) {
    struct Entry {
      uint32_t node, depth;
    };
    Entry stack[kStack];
    int top = 0;
    stack[top++] = {node, 0};
    while (top > 0) {
      const Entry e = stack[--top];
      const vs_pointshell_node& nd = shell->nodes[e.node];
      // Small clusters are evaluated without a test: their points cost about what the test would.
      const Verdict verdict = nd.count > kUntestedPoints || e.depth == 0 ? classify(nd) : kStraddles;
      if (verdict == kClear) {
        skipped += !counts;
        continue;
      }
      // A small cluster or a leaf, or a hierarchy deeper than the stack (a hostile file): all its points.
      // Under a budget an inside cluster is refined like any other, so that the cut can find its level.
      const bool run = nd.child_count == 0 || nd.count <= kUntestedPoints ||
                       (verdict == kInside && !budget) || top + int(nd.child_count) > kStack ||
                       e.depth + 1 >= uint32_t(kStack);
      if (counts) {
        ++counts->nodes[e.depth];
        if (run) {
          counts->run_points[e.depth] += nd.count;
          continue;
        }
      } else if (e.depth == cut) {
        voxshell::detail::contact_point_weighted(frame, *shell, nd.representative, double(nd.count), sums);
        represented += nd.count;
        continue;
      } else if (run) {
        take(nd.first, nd.count);
        continue;
      }
      // Children popped first to last (last to first in reverse).
      for (uint32_t c = 0; c < nd.child_count; ++c)
        stack[top++] = {nd.first_child + (reverse ? c : nd.child_count - 1 - c), e.depth + 1};
    }
  }
};

}  // namespace

extern "C" vs_status vs_contact_subtree(const vs_voxmap* map, const vs_pointshell* shell, uint32_t node,
                                        const vs_pose* pose, const vs_contact_params* params,
                                        vs_contact_result* out) {
  if (!out) return VS_ERR_INVALID_ARGUMENT;
  std::memset(out, 0, sizeof *out);
  Rotation R;
  if (!valid_args(map, shell, node, pose, params) || !rotation_of(pose->q, R)) return VS_ERR_INVALID_ARGUMENT;
  Walk w(map, shell, pose, R, *params);
  uint32_t cut = kStack;  // no cut
  if (params->point_budget) {
    DepthCounts counts;
    w.walk(node, params->point_budget, cut, &counts);
    cut = cut_for(counts, params->point_budget);
  }
  w.walk(node, params->point_budget, cut, nullptr);
  w.flush();  // the last run

  const double k = params->stiffness;
  double f_local[3], t_local[3];
  for (int a = 0; a < 3; ++a) f_local[a] = k * w.sums.dn[a], t_local[a] = k * w.sums.dqn[a];
  R.apply(f_local, out->force);
  R.apply(t_local, out->torque);
  out->max_depth = w.sums.max_depth;
  out->contacts = w.sums.contacts;
  out->evaluated = w.sums.evaluated;
  out->skipped_clusters = w.skipped;
  out->represented = w.represented;
  return VS_OK;
}

extern "C" uint32_t vs_contact_kernel_for(const vs_voxmap* map, const vs_pointshell* shell,
                                          const vs_contact_params* params) {
  if (!map || !shell || !params) return VS_KERNEL_SCALAR;
  return kernel_for(map, params->kernel) == g_simd && g_simd ? VS_KERNEL_SIMD : VS_KERNEL_SCALAR;
}

extern "C" vs_status vs_pose_rotate(const vs_pose* pose, const double v[3], double v_out[3]) {
  if (!v_out) return VS_ERR_INVALID_ARGUMENT;
  Rotation R;
  if (!pose || !v || !rotation_of(pose->q, R)) {
    v_out[0] = v_out[1] = v_out[2] = 0;
    return VS_ERR_INVALID_ARGUMENT;
  }
  R.apply(v, v_out);
  return VS_OK;
}

extern "C" vs_status vs_pose_apply(const vs_pose* pose, const double x[3], double x_out[3]) {
  const vs_status s = vs_pose_rotate(pose, x, x_out);
  if (s == VS_OK)
    for (int a = 0; a < 3; ++a) x_out[a] += pose->p[a];
  return s;
}

extern "C" void vs_contact_accumulate(vs_contact_result* sum, const vs_contact_result* part) {
  if (!sum || !part) return;
  for (int a = 0; a < 3; ++a) sum->force[a] += part->force[a], sum->torque[a] += part->torque[a];
  if (part->max_depth > sum->max_depth) sum->max_depth = part->max_depth;
  sum->contacts += part->contacts;
  sum->evaluated += part->evaluated;
  sum->skipped_clusters += part->skipped_clusters;
  sum->represented += part->represented;
}

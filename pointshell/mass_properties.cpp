#include "pointshell/mass_properties.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace voxshell {
namespace {

// Eberly's subexpressions for one coordinate of a triangle's vertices.
void subexpressions(double w0, double w1, double w2, double& f1, double& f2, double& f3, double& g0,
                    double& g1, double& g2) {
  const double t0 = w0 + w1;
  f1 = t0 + w2;
  const double t1 = w0 * w0;
  const double t2 = t1 + w1 * t0;
  f2 = t2 + w2 * f1;
  f3 = w0 * t1 + w1 * t2 + w2 * f2;
  g0 = f2 + w0 * (f1 + w0);
  g1 = f2 + w1 * (f1 + w1);
  g2 = f2 + w2 * (f1 + w2);
}

// Inertia about the center of mass from the second moments about the origin of the frame the center is in.
void inertia_about_com(MassProperties& m, double xx, double yy, double zz, double xy, double yz, double zx) {
  const Vec3 c = m.center_of_mass;
  const double v = m.volume;
  m.inertia[0][0] = yy + zz - v * (c.y * c.y + c.z * c.z);
  m.inertia[1][1] = zz + xx - v * (c.z * c.z + c.x * c.x);
  m.inertia[2][2] = xx + yy - v * (c.x * c.x + c.y * c.y);
  m.inertia[0][1] = m.inertia[1][0] = -(xy - v * c.x * c.y);
  m.inertia[1][2] = m.inertia[2][1] = -(yz - v * c.y * c.z);
  m.inertia[0][2] = m.inertia[2][0] = -(zx - v * c.z * c.x);
}

}  // namespace

MassProperties mesh_mass_properties(const std::vector<Vec3>& vertices,
                                    const std::vector<std::array<uint32_t, 3>>& triangles) {
  MassProperties m;
  if (vertices.empty() || triangles.empty()) return m;
  Vec3 lo = vertices[0], hi = vertices[0];
  for (const Vec3& v : vertices) lo = vmin(lo, v), hi = vmax(hi, v);
  const Vec3 origin = (lo + hi) * 0.5;
  double in[10] = {};  // 1, x, y, z, x^2, y^2, z^2, xy, yz, zx
  for (const auto& t : triangles) {
    const Vec3 p0 = vertices[t[0]] - origin, p1 = vertices[t[1]] - origin, p2 = vertices[t[2]] - origin;
    const Vec3 d = cross(p1 - p0, p2 - p0);
    double f1x, f2x, f3x, g0x, g1x, g2x, f1y, f2y, f3y, g0y, g1y, g2y, f1z, f2z, f3z, g0z, g1z, g2z;
    subexpressions(p0.x, p1.x, p2.x, f1x, f2x, f3x, g0x, g1x, g2x);
    subexpressions(p0.y, p1.y, p2.y, f1y, f2y, f3y, g0y, g1y, g2y);
    subexpressions(p0.z, p1.z, p2.z, f1z, f2z, f3z, g0z, g1z, g2z);
    in[0] += d.x * f1x;
    in[1] += d.x * f2x;
    in[2] += d.y * f2y;
    in[3] += d.z * f2z;
    in[4] += d.x * f3x;
    in[5] += d.y * f3y;
    in[6] += d.z * f3z;
    in[7] += d.x * (p0.y * g0x + p1.y * g1x + p2.y * g2x);
    in[8] += d.y * (p0.z * g0y + p1.z * g1y + p2.z * g2y);
    in[9] += d.z * (p0.x * g0z + p1.x * g1z + p2.x * g2z);
  }
  const double mult[10] = {1.0 / 6,  1.0 / 24, 1.0 / 24,  1.0 / 24,  1.0 / 60,
                           1.0 / 60, 1.0 / 60, 1.0 / 120, 1.0 / 120, 1.0 / 120};
  for (int i = 0; i < 10; ++i) in[i] *= mult[i];
  // Inward-facing triangles flip every integral's sign together.
  if (in[0] < 0)
    for (double& v : in) v = -v;
  m.volume = m.mass = in[0];
  m.density = 1;
  if (!(m.volume > 0)) return m;
  m.center_of_mass = Vec3{in[1], in[2], in[3]} / m.volume;
  inertia_about_com(m, in[4], in[5], in[6], in[7], in[8], in[9]);
  m.center_of_mass = m.center_of_mass + origin;
  m.from_closed_mesh = true;
  return m;
}

MassProperties voxel_mass_properties(const std::vector<Vec3>& centers, double h) {
  MassProperties m;
  if (centers.empty() || !(h > 0)) return m;
  const Vec3 origin = centers[centers.size() / 2];
  const double cell = h * h * h;
  Vec3 sum{0, 0, 0};
  double xx = 0, yy = 0, zz = 0, xy = 0, yz = 0, zx = 0;
  for (const Vec3& c : centers) {
    const Vec3 r = c - origin;
    sum = sum + r;
    xx += r.x * r.x, yy += r.y * r.y, zz += r.z * r.z, xy += r.x * r.y, yz += r.y * r.z, zx += r.z * r.x;
  }
  const double n = double(centers.size());
  m.volume = m.mass = n * cell;
  m.density = 1;
  m.center_of_mass = sum / n;
  // Each cube's own second moment about its center is h^2/12 per axis.
  const double own = n * cell * h * h / 12.0;
  inertia_about_com(m, xx * cell + own, yy * cell + own, zz * cell + own, xy * cell, yz * cell, zx * cell);
  m.center_of_mass = m.center_of_mass + origin;
  return m;
}

void symmetric_eigen(const double m[3][3], double values[3], double vectors[3][3]) {
  double a[3][3], v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i][j] = 0.5 * (m[i][j] + m[j][i]);
  double scale = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) scale = std::max(scale, std::fabs(a[i][j]));
  for (int sweep = 0; sweep < 64 && scale > 0; ++sweep) {
    const double off = std::fabs(a[0][1]) + std::fabs(a[0][2]) + std::fabs(a[1][2]);
    if (off <= 1e-17 * scale) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0) continue;
        // Rotation that zeroes a[p][q] (the stable formulas of Golub & Van Loan, Algorithm 8.5.1).
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::fabs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) {  // columns p, q
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {  // rows p, q
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int x, int y) { return a[x][x] < a[y][y]; });
  for (int r = 0; r < 3; ++r) {
    values[r] = a[order[r]][order[r]];
    for (int k = 0; k < 3; ++k) vectors[r][k] = v[k][order[r]];  // eigenvectors are the columns of v
  }
  const Vec3 e0{vectors[0][0], vectors[0][1], vectors[0][2]}, e1{vectors[1][0], vectors[1][1], vectors[1][2]};
  const Vec3 e2 = cross(e0, e1);  // right-handed third axis (the eigenvector up to sign)
  vectors[2][0] = e2.x, vectors[2][1] = e2.y, vectors[2][2] = e2.z;
}

MassProperties with_density(MassProperties m, double density) {
  const double f = density / m.density;
  m.mass *= f;
  m.density = density;
  for (auto& row : m.inertia)
    for (double& v : row) v *= f;
  symmetric_eigen(m.inertia, m.principal_moments, m.principal_axes);
  for (double& v : m.principal_moments)
    v = std::max(v, 0.0);  // rounding can leave -0 or -tiny on flat solids
  return m;
}

}  // namespace voxshell

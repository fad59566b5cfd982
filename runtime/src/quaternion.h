// Unit quaternions (w, x, y, z) shared by the runtime's contact, dynamics and tick code.
#pragma once
#include <cmath>

namespace voxshell::detail {

inline void qmul(const double a[4], const double b[4], double out[4]) {
  const double w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  const double x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  const double y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  const double z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
  out[0] = w, out[1] = x, out[2] = y, out[3] = z;
}

// q / |q|; false for a zero or non-finite q.
inline bool qunit(const double q[4], double out[4]) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(n > 1e-300) || !std::isfinite(n)) return false;
  for (int i = 0; i < 4; ++i) out[i] = q[i] / n;
  return true;
}

// The rotation matrix of a unit quaternion.
inline void qmatrix(const double q[4], double R[3][3]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  R[0][0] = 1 - 2 * (y * y + z * z), R[0][1] = 2 * (x * y - w * z), R[0][2] = 2 * (x * z + w * y);
  R[1][0] = 2 * (x * y + w * z), R[1][1] = 1 - 2 * (x * x + z * z), R[1][2] = 2 * (y * z - w * x);
  R[2][0] = 2 * (x * z - w * y), R[2][1] = 2 * (y * z + w * x), R[2][2] = 1 - 2 * (x * x + y * y);
}

// v rotated by the unit quaternion q.
inline void qrotate(const double q[4], const double v[3], double out[3]) {
  double R[3][3];
  qmatrix(q, R);
  const double x = R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2];
  const double y = R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2];
  const double z = R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2];
  out[0] = x, out[1] = y, out[2] = z;
}

// The pose (p, q) of a body placed at (ps, qs) in the world, seen from a frame placed at (pm, unit qm):
// q = conj(qm) qs, p = conj(qm) (ps - pm). Forces found in that frame go back to the world by qrotate(qm, .).
inline void pose_in_frame(const double pm[3], const double qm[4], const double ps[3], const double qs[4],
                          double p[3], double q[4]) {
  const double conj[4] = {qm[0], -qm[1], -qm[2], -qm[3]};
  qmul(conj, qs, q);
  const double d[3] = {ps[0] - pm[0], ps[1] - pm[1], ps[2] - pm[2]};
  qrotate(conj, d, p);
}

}  // namespace voxshell::detail

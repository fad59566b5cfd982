// Virtual coupling and rigid-body motion of the dynamic object (voxshell/dynamics.h).
#include "voxshell/dynamics.h"

#include <cmath>
#include <cstring>

#include "quaternion.h"

namespace {

using voxshell::detail::qmul;
bool normalise(double q[4]) {
  return voxshell::detail::qunit(q, q);
}
void rotation(const double q[4], double R[3][3]) {
  voxshell::detail::qmatrix(q, R);
}

bool finite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}
double dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
void cross3(const double a[3], const double b[3], double out[3]) {
  const double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
  out[0] = x, out[1] = y, out[2] = z;
}
void mul(const double M[3][3], const double v[3], double out[3]) {
  const double a = dot3(M[0], v), b = dot3(M[1], v), c = dot3(M[2], v);
  out[0] = a, out[1] = b, out[2] = c;
}
void mul_t(const double M[3][3], const double v[3], double out[3]) {
  double o[3];
  for (int c = 0; c < 3; ++c) o[c] = M[0][c] * v[0] + M[1][c] * v[1] + M[2][c] * v[2];
  std::memcpy(out, o, sizeof o);
}
bool invert(const double m[3][3], double inv[3][3]) {
  const double c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1], c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2],
               c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
  const double det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
  if (!(det > 0) || !std::isfinite(det)) return false;
  const double s = 1 / det;
  inv[0][0] = c00 * s, inv[1][0] = c01 * s, inv[2][0] = c02 * s;
  inv[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * s;
  inv[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * s;
  inv[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * s;
  inv[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * s;
  inv[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * s;
  inv[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * s;
  return true;
}
// Solves A x = b for a general 3x3 A (Cramer's rule); false when A is singular.
bool solve(const double A[3][3], const double b[3], double x[3]) {
  auto det3 = [](const double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double d = det3(A);
  if (!(std::fabs(d) > 1e-300) || !std::isfinite(d)) return false;
  for (int c = 0; c < 3; ++c) {
    double M[3][3];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) M[r][k] = k == c ? b[r] : A[r][k];
    x[c] = det3(M) / d;
  }
  return true;
}

// A usable body: positive mass, finite positive-definite inertia; its inverse inertia.
bool body_ok(const vs_body* b, double inv[3][3]) {
  return b && b->mass > 0 && std::isfinite(b->mass) && finite(&b->inertia[0][0], 9) &&
         invert(b->inertia, inv);
}
// Smallest eigenvalue of a symmetric 3x3 matrix (trigonometric closed form).
double smallest_eigenvalue(const double a[3][3]) {
  const double p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
  const double tr = (a[0][0] + a[1][1] + a[2][2]) / 3;
  if (p1 == 0) return std::fmin(a[0][0], std::fmin(a[1][1], a[2][2]));
  const double p2 = (a[0][0] - tr) * (a[0][0] - tr) + (a[1][1] - tr) * (a[1][1] - tr) +
                    (a[2][2] - tr) * (a[2][2] - tr) + 2 * p1;
  const double p = std::sqrt(p2 / 6);
  double b[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) b[i][j] = (a[i][j] - (i == j ? tr : 0)) / p;
  const double det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) -
                     b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0]) +
                     b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
  const double r = std::fmax(-1.0, std::fmin(1.0, det / 2));
  const double phi = std::acos(r) / 3;
  return tr + 2 * p * std::cos(phi + 2 * M_PI / 3);  // the smallest of the three
}

}  // namespace

extern "C" {

vs_status vs_coupling_wrench(const vs_coupling* c, const vs_body_state* h, const vs_body_state* o,
                             double force[3], double torque[3]) {
  if (!c || !h || !o || !force || !torque) return VS_ERR_INVALID_ARGUMENT;
  for (int a = 0; a < 3; ++a) force[a] = 0, torque[a] = 0;
  if (!finite(&c->k_t, 4) || !finite(h->p, 3) || !finite(h->q, 4) || !finite(h->v, 3) || !finite(h->w, 3) ||
      !finite(o->p, 3) || !finite(o->q, 4) || !finite(o->v, 3) || !finite(o->w, 3))
    return VS_ERR_INVALID_ARGUMENT;
  // Translation: spring along d, damping of the relative velocity's component along d, towards the handle
  // only.
  double d[3], v[3];
  for (int a = 0; a < 3; ++a) d[a] = h->p[a] - o->p[a], v[a] = o->v[a] - h->v[a];
  const double d2 = dot3(d, d), vd = dot3(v, d);
  for (int a = 0; a < 3; ++a) {
    force[a] = c->k_t * d[a];
    if (d2 > 0 && vd > 0) force[a] -= c->c_t * (vd / d2) * d[a];
  }
  // Rotation: theta turns the object's orientation into the handle's (shortest way).
  double qh[4], qo[4];
  std::memcpy(qh, h->q, sizeof qh);
  std::memcpy(qo, o->q, sizeof qo);
  if (!normalise(qh) || !normalise(qo)) return VS_ERR_INVALID_ARGUMENT;
  const double qo_conj[4] = {qo[0], -qo[1], -qo[2], -qo[3]};
  double r[4];
  qmul(qh, qo_conj, r);
  if (r[0] < 0)
    for (double& x : r) x = -x;
  const double s = std::sqrt(r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
  double theta[3] = {0, 0, 0};
  if (s > 0) {
    const double angle = 2 * std::atan2(s, r[0]);
    for (int a = 0; a < 3; ++a) theta[a] = r[a + 1] / s * angle;
  }
  double w[3];
  for (int a = 0; a < 3; ++a) w[a] = o->w[a] - h->w[a];
  const double t2 = dot3(theta, theta), wt = dot3(w, theta);
  for (int a = 0; a < 3; ++a) {
    torque[a] = c->k_r * theta[a];
    if (t2 > 0 && wt > 0) torque[a] -= c->c_r * (wt / t2) * theta[a];
  }
  return VS_OK;
}

vs_status vs_coupling_defaults(const vs_body* body, double max_stiffness, vs_coupling* out) {
  if (!out) return VS_ERR_INVALID_ARGUMENT;
  std::memset(out, 0, sizeof *out);
  double inv[3][3];
  if (!body_ok(body, inv) || !(max_stiffness > 0) || !std::isfinite(max_stiffness))
    return VS_ERR_INVALID_ARGUMENT;
  const double j = smallest_eigenvalue(body->inertia);
  if (!(j > 0)) return VS_ERR_INVALID_ARGUMENT;
  const double omega = std::sqrt(max_stiffness / body->mass);
  out->k_t = max_stiffness;
  out->c_t = 2 * body->mass * omega;  // 2 sqrt(k m)
  out->k_r = j * omega * omega;
  out->c_r = 2 * j * omega;
  return VS_OK;
}

vs_status vs_coupling_stable(const vs_body* body, const vs_coupling* c, double k_t_extra, double k_r_extra,
                             double dt) {
  double inv[3][3];
  if (!body_ok(body, inv) || !c || !(dt > 0) || !std::isfinite(dt) || !(k_t_extra >= 0) ||
      !(k_r_extra >= 0) || !std::isfinite(k_t_extra) || !std::isfinite(k_r_extra) || !finite(&c->k_t, 4))
    return VS_ERR_INVALID_ARGUMENT;
  const double j = smallest_eigenvalue(body->inertia);
  if (!(j > 0)) return VS_ERR_INVALID_ARGUMENT;
  auto stable = [dt](double k, double damping, double m) {
    const double a = damping * dt / m, b = k * dt * dt / m;
    return a < 2 && b + 2 * a < 4;
  };
  return stable(c->k_t + k_t_extra, c->c_t, body->mass) && stable(c->k_r + k_r_extra, c->c_r, j)
             ? VS_OK
             : VS_ERR_UNSTABLE;
}

vs_status vs_body_step(const vs_body* body, vs_body_state* s, const double force[3], const double torque[3],
                       double dt) {
  double J_inv[3][3];
  if (!body_ok(body, J_inv) || !s || !force || !torque || !(dt > 0) || !std::isfinite(dt) ||
      !finite(force, 3) || !finite(torque, 3) || !finite(s->p, 3) || !finite(s->q, 4) || !finite(s->v, 3) ||
      !finite(s->w, 3))
    return VS_ERR_INVALID_ARGUMENT;
  double q[4];
  std::memcpy(q, s->q, sizeof q);
  if (!normalise(q)) return VS_ERR_INVALID_ARGUMENT;
  double R[3][3];
  rotation(q, R);
  // Velocities first (semi-implicit), then the pose with the new velocities.
  double v[3], p[3];
  for (int a = 0; a < 3; ++a) v[a] = s->v[a] + dt * force[a] / body->mass;
  for (int a = 0; a < 3; ++a) p[a] = s->p[a] + dt * v[a];
  // Euler's equations in the body frame, J dw/dt = M - w x J w: the torque explicitly, the gyroscopic term
  // implicitly with one Newton step (E. Catto, "Numerical Methods", GDC 2015): the explicit gyroscopic term
  // gains energy on a tumbling body, the implicit one does not.
  double wb[3], mb[3], dw[3];
  mul_t(R, s->w, wb);
  mul_t(R, torque, mb);
  mul(J_inv, mb, dw);
  for (int a = 0; a < 3; ++a) wb[a] += dt * dw[a];
  {
    const double(&J)[3][3] = body->inertia;
    double jw[3], f[3];
    mul(J, wb, jw);
    cross3(wb, jw, f);
    for (double& x : f) x *= dt;  // f(w) = J (w - w1) + dt w x J w, at w = w1
    // Jacobian J + dt (skew(w) J - skew(J w)).
    const double sw[3][3] = {{0, -wb[2], wb[1]}, {wb[2], 0, -wb[0]}, {-wb[1], wb[0], 0}};
    const double sj[3][3] = {{0, -jw[2], jw[1]}, {jw[2], 0, -jw[0]}, {-jw[1], jw[0], 0}};
    double jac[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        double swj = 0;
        for (int k = 0; k < 3; ++k) swj += sw[r][k] * J[k][c];
        jac[r][c] = J[r][c] + dt * (swj - sj[r][c]);
      }
    double step[3];
    if (solve(jac, f, step))
      for (int a = 0; a < 3; ++a) wb[a] -= step[a];
  }
  double w[3];
  mul(R, wb, w);
  // Orientation: the exact rotation by the new angular velocity over dt (unit length preserved).
  const double wn = std::sqrt(dot3(w, w)), half = 0.5 * wn * dt;
  double dq[4] = {std::cos(half), 0, 0, 0};
  if (wn > 0) {
    const double k = std::sin(half) / wn;
    for (int a = 0; a < 3; ++a) dq[a + 1] = w[a] * k;
  }
  double qn[4];
  qmul(dq, q, qn);
  if (!normalise(qn) || !finite(p, 3) || !finite(v, 3) || !finite(w, 3)) return VS_ERR_INVALID_ARGUMENT;
  std::memcpy(s->p, p, sizeof p);
  std::memcpy(s->v, v, sizeof v);
  std::memcpy(s->w, w, sizeof w);
  std::memcpy(s->q, qn, sizeof qn);
  return VS_OK;
}

double vs_body_kinetic_energy(const vs_body* body, const vs_body_state* s) {
  if (!body || !s) return 0;
  double q[4];
  std::memcpy(q, s->q, sizeof q);
  if (!normalise(q)) return 0;
  double R[3][3], wb[3], jw[3];
  rotation(q, R);
  mul_t(R, s->w, wb);
  mul(body->inertia, wb, jw);
  return 0.5 * body->mass * dot3(s->v, s->v) + 0.5 * dot3(wb, jw);
}

}  // extern "C"

/* voxshell runtime: the dynamic object's motion and its virtual coupling to the haptic handle (lecture
 * "virtual coupling" and "Simulation of the Motion of the Dynamic Object"; the coupling of J. E. Colgate,
 * M. C. Stanley and J. M. Brown, "Issues in the haptic display of tool use", IROS 1995, as McNeely et al.
 * 1999 use it).
 *
 * Virtual coupling, a 6-DoF spring-damper between the handle and the object:
 *     F = k_T d - c_T v_d        M = k_R theta - c_R w_theta
 * with d the displacement from the object to the handle and theta the rotation vector (axis * angle) that
 * turns the object's orientation into the handle's. As the lecture details, the damping uses only the
 * velocity component along d (v_d, the object's velocity relative to the handle, projected on d) and is
 * switched off when that component points away from the handle; rotation alike with the relative angular
 * velocity along theta. The wrench acts on the object; the handle receives its negation. Vectors are
 * expressed in the world frame here: the result is the same vector as the lecture's handle-frame form,
 * rotated.
 *
 * Motion: the total wrench F = F_coupling + (1/N) sum F_i (and M alike) drives F = m a and M = J alpha +
 * w x J w at a constant step dt, by semi-implicit (symplectic) Euler: velocities first, then the pose with
 * the new velocities; the orientation is a unit quaternion, turned by the exact rotation of the new angular
 * velocity and renormalised every step; Euler's equations are applied in the body frame with the body's
 * inertia tensor about its center of mass, the gyroscopic term implicitly (one Newton step), so a tumbling
 * body gains no energy.
 *
 * Contracts: SI units (m, kg, s, N, N m, rad); poses are the center of mass in the world and the orientation
 * (w, x, y, z) mapping body to world. No allocation, locking, exceptions or logging; reentrant. A non-finite
 * input leaves the state unchanged and returns VS_ERR_INVALID_ARGUMENT.
 */
#ifndef VOXSHELL_DYNAMICS_H
#define VOXSHELL_DYNAMICS_H

#include "voxshell/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct vs_coupling {
  double k_t, c_t; /* translational stiffness (N/m) and damping (N s/m) */
  double k_r, c_r; /* rotational stiffness (N m/rad) and damping (N m s/rad) */
} vs_coupling;

typedef struct vs_body {
  double mass;          /* kg, > 0 */
  double inertia[3][3]; /* body frame, about the center of mass, kg m^2, symmetric positive definite */
} vs_body;

typedef struct vs_body_state {
  double p[3]; /* center of mass, world */
  double q[4]; /* orientation, unit quaternion w, x, y, z: body to world */
  double v[3]; /* linear velocity, world */
  double w[3]; /* angular velocity, world */
} vs_body_state;

/* Coupling wrench on the object, from the handle's pose (p, q) and velocities (v, w, world frame). */
VS_API vs_status vs_coupling_wrench(const vs_coupling* coupling, const vs_body_state* handle,
                                    const vs_body_state* object, double force[3], double torque[3]);

/* Defaults from a device's limits: k_t the device's largest stable stiffness, critically damped for the
 * object's mass; rotation with the same natural frequency, critically damped for the smallest principal
 * moment. */
VS_API vs_status vs_coupling_defaults(const vs_body* body, double max_stiffness, vs_coupling* out);

/* Whether vs_body_step() at dt is stable for this body held by the coupling plus extra springs (k_t_extra in
 * N/m, k_r_extra in N m/rad, undamped, e.g. the contacts' largest stiffness). One semi-implicit Euler step of
 * m x'' = -k x - c x' is stable iff c dt / m < 2 and k dt^2 / m + 2 c dt / m < 4 (Jury's test on the step's
 * matrix); rotation alike with the smallest principal moment. VS_OK, VS_ERR_UNSTABLE, or
 * VS_ERR_INVALID_ARGUMENT. */
VS_API vs_status vs_coupling_stable(const vs_body* body, const vs_coupling* coupling, double k_t_extra,
                                    double k_r_extra, double dt);

/* One step of dt seconds under the total force and torque (world frame, about the center of mass). */
VS_API vs_status vs_body_step(const vs_body* body, vs_body_state* state, const double force[3],
                              const double torque[3], double dt);

/* Kinetic energy of the body (J). */
VS_API double vs_body_kinetic_energy(const vs_body* body, const vs_body_state* state);

#ifdef __cplusplus
}
#endif

#endif /* VOXSHELL_DYNAMICS_H */

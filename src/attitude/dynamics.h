/* Rigid-body dynamics on a circular orbit: the reference frame's rate, the
 * gravity-gradient torque and the gyroscopic term of Euler's equation (28). */
#ifndef DYNAMICS_H
#define DYNAMICS_H

typedef enum { FRAME_ORBITAL = 1, FRAME_INERTIAL = 2 } reference_frame;

/* n = sqrt(mu / R^3), rad/s */
double orbit_rate(double mu, double radius);

/* omega0 in reference axes: (0, 0, -n) for the orbital frame, 0 for the inertial */
void reference_frame_rate(reference_frame frame, double n, double omega0[3]);

/* M_g = 3 n^2 [s_r x] J s_r with s_r the orbit's unit radius vector in body
 * axes: S e2 in the orbital frame, S (sin nt, cos nt, 0) in the inertial one */
void gravity_gradient_torque(const double s[3][3], const double inertia[3][3], double n,
                             reference_frame frame, double time, double m_g[3]);

/* dM_g/dt along the motion: the attitude S turning at omega_relative (body
 * axes, relative to the reference frame) and, in the inertial frame, the radius */
void gravity_gradient_torque_rate(const double s[3][3], const double inertia[3][3], double n,
                                  reference_frame frame, double time, const double omega_relative[3],
                                  double m_g_rate[3]);

/* [omega x] J omega */
void gyroscopic_torque(const double inertia[3][3], const double omega[3], double out[3]);

#endif

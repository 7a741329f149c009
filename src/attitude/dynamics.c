#include "dynamics.h"

#include <math.h>

#include "linalg.h"

double orbit_rate(double mu, double radius)
{
    return sqrt(mu / (radius * radius * radius));
}

/* orbital frame: y0 along the radius, x0 along the motion, z0 = x0 x y0 */
void reference_frame_rate(reference_frame frame, double n, double omega0[3])
{
    omega0[0] = 0.0;
    omega0[1] = 0.0;
    omega0[2] = frame == FRAME_ORBITAL ? -n : 0.0;
}

void gravity_gradient_torque(const double s[3][3], const double inertia[3][3], double n,
                             reference_frame frame, double time, double m_g[3])
{
    double radius_reference[3] = {0.0, 1.0, 0.0};
    /* inertial frame: the orbital frame of time 0 turned by -n t about z0, at the
     * FMU's absolute time (docs/MODEL.md, "Gravity-gradient torque") */
    if (frame == FRAME_INERTIAL) {
        radius_reference[0] = sin(n * time);
        radius_reference[1] = cos(n * time);
    }
    double radius_body[3], j_radius[3];
    mat3_mul_vec(s, radius_reference, radius_body);
    mat3_mul_vec(inertia, radius_body, j_radius);
    vec3_cross(radius_body, j_radius, m_g);
    for (int i = 0; i < 3; i++) m_g[i] *= 3.0 * n * n;
}

void gyroscopic_torque(const double inertia[3][3], const double omega[3], double out[3])
{
    double momentum[3];
    mat3_mul_vec(inertia, omega, momentum);
    vec3_cross(omega, momentum, out);
}

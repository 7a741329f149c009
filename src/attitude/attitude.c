#include "attitude.h"

#include <math.h>
#include <stddef.h>

#include "linalg.h"

const attitude_parameterization *attitude_parameterization_of(int set)
{
    switch (set) {
    case ATTITUDE_EULER312: return &ATTITUDE_EULER312_SET;
    case ATTITUDE_QUATERNION: return &ATTITUDE_QUATERNION_SET;
    case ATTITUDE_RODRIGUES: return &ATTITUDE_RODRIGUES_SET;
    case ATTITUDE_MRP: return &ATTITUDE_MRP_SET;
    default: return NULL;
    }
}

void attitude_rate(const attitude_parameterization *set, const double p[],
                   const double omega_relative[3], double p_dot[])
{
    double b[12];
    set->b(p, b);
    matrix_mul_vec(set->size, 3, b, omega_relative, p_dot);
    for (int i = 0; i < set->size; i++) {
        p_dot[i] /= set->k;
    }
}

void attitude_convert(const attitude_parameterization *from, const double p_in[],
                      const attitude_parameterization *to, double p_out[])
{
    double lambda[4];
    from->to_quaternion(p_in, lambda);
    to->from_quaternion(lambda, p_out);
}

/* 2 atan2(|v|, |s|) of conj(a) b = (s, v): well conditioned at every angle,
 * where 2 acos(s / |a||b|) turns the last bit of s into 1e-12 rad near 0. */
double quaternion_angle_between(const double a[4], const double b[4])
{
    const double scalar = a[0] * b[0] + vec3_dot(&a[1], &b[1]);
    double vector[3];
    vec3_cross(&a[1], &b[1], vector);
    for (int i = 0; i < 3; i++) vector[i] = a[0] * b[i + 1] - b[0] * a[i + 1] - vector[i];
    return 2.0 * atan2(sqrt(vec3_dot(vector, vector)), fabs(scalar));
}

void quaternion_multiply(const double a[4], const double b[4], double out[4])
{
    double cross[3];
    vec3_cross(&a[1], &b[1], cross);
    const double scalar = a[0] * b[0] - vec3_dot(&a[1], &b[1]);
    for (int i = 0; i < 3; i++) {
        out[i + 1] = a[0] * b[i + 1] + b[0] * a[i + 1] + cross[i];
    }
    out[0] = scalar;
}

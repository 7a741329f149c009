#include "validation.h"

#include <math.h>

#include "attitude.h"
#include "linalg.h"

bool valid_inertia(const fmu_instance *instance, const double inertia[3][3], double inverse[3][3])
{
    const double scale = fabs(inertia[0][0]) + fabs(inertia[1][1]) + fabs(inertia[2][2]);
    for (int i = 0; i < 3; i++) {
        for (int j = i + 1; j < 3; j++) {
            if (fabs(inertia[i][j] - inertia[j][i]) > 1e-9 * scale) {
                fmu_log(instance, FMU_ERROR, "J[%d,%d] = %g and J[%d,%d] = %g: the inertia tensor J must be symmetric",
                        i + 1, j + 1, inertia[i][j], j + 1, i + 1, inertia[j][i]);
                return false;
            }
        }
    }
    if (!mat3_spd_inverse(inertia, inverse)) {
        fmu_log(instance, FMU_ERROR,
                "J = [[%g, %g, %g], [%g, %g, %g], [%g, %g, %g]] kg.m2 is not positive definite",
                inertia[0][0], inertia[0][1], inertia[0][2], inertia[1][0], inertia[1][1], inertia[1][2],
                inertia[2][0], inertia[2][1], inertia[2][2]);
        return false;
    }
    return true;
}

bool valid_positive(const fmu_instance *instance, const char *name, double value)
{
    if (value > 0.0) return true;
    fmu_log(instance, FMU_ERROR, "%s = %g must be > 0", name, value);
    return false;
}

bool valid_singularity_limits(const fmu_instance *instance, double gamma_max, double q_norm_max)
{
    if (!(gamma_max > 0.0 && gamma_max < PI / 2)) {
        fmu_log(instance, FMU_ERROR, "gammaMax = %g rad must lie in (0, pi/2)", gamma_max);
        return false;
    }
    return valid_positive(instance, "qNormMax", q_norm_max);
}

bool valid_attitude(const fmu_instance *instance, const char *name, int set, const double p[],
                    double gamma_max, double q_norm_max)
{
    switch (set) {
    case ATTITUDE_EULER312:
        if (fabs(p[0]) <= gamma_max) return true;
        fmu_log(instance, FMU_ERROR, "%s[1] = %g rad (gamma) is beyond gammaMax = %g rad: the angle kinematics (12) "
                "are singular at +-90 deg", name, p[0], gamma_max);
        return false;
    case ATTITUDE_QUATERNION:
        if (p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + p[3] * p[3] > 1e-24) return true;
        fmu_log(instance, FMU_ERROR, "%s = (%g, %g, %g, %g) is zero: a quaternion needs a non-zero norm", name,
                p[0], p[1], p[2], p[3]);
        return false;
    case ATTITUDE_RODRIGUES:
        if (sqrt(vec3_dot(p, p)) <= q_norm_max) return true;
        fmu_log(instance, FMU_ERROR, "|%s| = %g is beyond qNormMax = %g: Rodrigues parameters grow without bound "
                "towards a rotation of 180 deg", name, sqrt(vec3_dot(p, p)), q_norm_max);
        return false;
    default:
        return true;
    }
}

fmu_status normalize_quaternion_parameter(const fmu_instance *instance, const char *name, const double lambda[4],
                                          double unit[4])
{
    const double norm = sqrt(lambda[0] * lambda[0] + lambda[1] * lambda[1] + lambda[2] * lambda[2] +
                             lambda[3] * lambda[3]);
    for (int i = 0; i < 4; i++) unit[i] = lambda[i] / norm;
    if (fabs(norm - 1.0) <= 1e-12) return FMU_OK;
    fmu_log(instance, FMU_WARNING, "|%s| = %.17g is not 1: the quaternion is normalised", name, norm);
    return FMU_WARNING;
}

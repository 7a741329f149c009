/* AttitudeController model callbacks (controller_model.h): start, the law as
 * outputs, the step; for model exchange (no states) the event indicator of the
 * law's limit and the event that ends the run there. */
#include <math.h>
#include <string.h>

#include "attitude.h"
#include "controller.h"
#include "controller_model.h"
#include "dynamics.h"
#include "linalg.h"
#include "target_program.h"
#include "validation.h"

/* measured quaternions farther than this from unit norm are refused */
#define QUATERNION_NORM_TOLERANCE 1e-3

fmu_status controller_start(void *data, double start_time, const fmu_instance *instance)
{
    (void)start_time;
    controller_data *d = data;
    if (!attitude_parameterization_of(d->law_set)) {
        fmu_log(instance, FMU_ERROR, "law = %d is not 1..4", d->law_set);
        return FMU_ERROR;
    }
    const int frame = d->orbit.reference_frame;
    if (frame != FRAME_ORBITAL && frame != FRAME_INERTIAL) {
        fmu_log(instance, FMU_ERROR, "referenceFrame = %d is not 1 (orbital) or 2 (inertial)", frame);
        return FMU_ERROR;
    }
    double inverse[3][3];
    if (!valid_positive(instance, "tau", d->law.tau) || !valid_inertia(instance, mat3_const(d->law.inertia), inverse) ||
        !valid_positive(instance, "mu", d->mu) || !valid_positive(instance, "R", d->radius) ||
        !valid_singularity_limits(instance, d->gamma_max, d->q_norm_max)) {
        return FMU_ERROR;
    }
    if (d->program) {
        for (int i = 0; i < 3; i++) {
            if (d->phi_amplitude[i] != 0.0 && !(d->phi_period[i] > 0.0)) {
                fmu_log(instance, FMU_ERROR, "Phi_period[%d] = %g s must be > 0 where Phi_amplitude[%d] = %g is not 0",
                        i + 1, d->phi_period[i], i + 1, d->phi_amplitude[i]);
                return FMU_ERROR;
            }
        }
    }
    fmu_status status = FMU_OK;
    if (d->law_set == ATTITUDE_QUATERNION && !d->program) {
        if (!valid_attitude(instance, "Lambda_target", ATTITUDE_QUATERNION, d->lambda_target, d->gamma_max,
                            d->q_norm_max)) {
            return FMU_ERROR;
        }
        status = normalize_quaternion_parameter(instance, "Lambda_target", d->lambda_target, d->lambda_target_unit);
    }
    d->orbit.n = orbit_rate(d->mu, d->radius);
    reference_frame_rate((reference_frame)frame, d->orbit.n, d->orbit.omega0);
    return status;
}

/* The measured attitude in the law's set; the quaternion divided by its norm. */
static fmu_status measured_attitude(const controller_data *d, double p[4], const fmu_instance *instance)
{
    const double *inputs[] = {NULL, d->phi, d->lambda, d->q, d->sigma};
    const int size = d->law_set == ATTITUDE_QUATERNION ? 4 : 3;
    memcpy(p, inputs[d->law_set], (size_t)size * sizeof(double));
    if (d->law_set != ATTITUDE_QUATERNION) return FMU_OK;
    const double norm = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + p[3] * p[3]);
    if (!(fabs(norm - 1.0) <= QUATERNION_NORM_TOLERANCE)) {
        fmu_log(instance, FMU_ERROR, "input |Lambda| = %g is farther than %g from 1: not an attitude quaternion",
                norm, QUATERNION_NORM_TOLERANCE);
        return FMU_ERROR;
    }
    for (int i = 0; i < 4; i++) p[i] /= norm;
    return FMU_OK;
}

/* The target at `time` in the law's set, and in angles for the output Phi_s. */
static void current_target(controller_data *d, const attitude_parameterization *set, double time,
                           attitude_target *target)
{
    if (d->program) {
        double phi_dot[3], phi_ddot[3];
        euler_program(d->phi_target, d->phi_amplitude, d->phi_period, d->phi_phase, time, d->phi_s, phi_dot,
                      phi_ddot);
        map_euler_target(set, d->phi_s, phi_dot, phi_ddot, target);
        return;
    }
    const double *constants[] = {NULL, d->phi_target, d->lambda_target_unit, d->q_target, d->sigma_target};
    memset(target, 0, sizeof *target);
    memcpy(target->p, constants[d->law_set], (size_t)set->size * sizeof(double));
    if (set == &ATTITUDE_EULER312_SET) {
        memcpy(d->phi_s, target->p, sizeof d->phi_s);
    } else {
        attitude_convert(set, target->p, &ATTITUDE_EULER312_SET, d->phi_s);
    }
}

/* Shortest path for the quaternion law: the target and its derivatives
 * negated when Lambda^T Lambda_S < 0 (docs/MODEL.md). */
static void nearer_quaternion_target(const double lambda[4], attitude_target *target)
{
    const double dot = lambda[0] * target->p[0] + lambda[1] * target->p[1] + lambda[2] * target->p[2] +
                       lambda[3] * target->p[3];
    if (dot >= 0.0) return;
    for (int i = 0; i < 4; i++) {
        target->p[i] = -target->p[i];
        target->p_dot[i] = -target->p_dot[i];
        target->p_ddot[i] = -target->p_ddot[i];
    }
}

/* The margin of the measured attitude p to the limit of the law's set:
 * gammaMax^2 - gamma^2, qNormMax^2 - |q|^2, 1 for the others (no limit). */
static double law_margin(const controller_data *d, const double p[])
{
    switch (d->law_set) {
    case ATTITUDE_EULER312: return d->gamma_max * d->gamma_max - p[0] * p[0];
    case ATTITUDE_RODRIGUES: return d->q_norm_max * d->q_norm_max - vec3_dot(p, p);
    default: return 1.0;
    }
}

/* The measured attitude where the law's kinematics are singular, or NULL. */
static const char *singularity(const controller_data *d, const double p[], double *value, double *limit)
{
    if (d->law_set == ATTITUDE_EULER312 && !(fabs(p[0]) <= d->gamma_max)) {
        *value = p[0];
        *limit = d->gamma_max;
        return "gamma (rad) is beyond gammaMax: the angle law (31) is singular at +-90 deg";
    }
    if (d->law_set == ATTITUDE_RODRIGUES && !(sqrt(vec3_dot(p, p)) <= d->q_norm_max)) {
        *value = sqrt(vec3_dot(p, p));
        *limit = d->q_norm_max;
        return "|q| is beyond qNormMax: the Rodrigues law (41) is unbounded at 180 deg";
    }
    return NULL;
}

fmu_status controller_outputs(void *data, double time, const fmu_instance *instance)
{
    controller_data *d = data;
    const attitude_parameterization *set = attitude_parameterization_of(d->law_set);
    if (!set) {
        fmu_log(instance, FMU_ERROR, "law = %d is not 1..4", d->law_set);
        return FMU_ERROR;
    }
    double p[4];
    if (measured_attitude(d, p, instance) != FMU_OK) return FMU_ERROR;
    attitude_target target;
    current_target(d, set, time, &target);
    if (set == &ATTITUDE_QUATERNION_SET) nearer_quaternion_target(p, &target);
    decomposition_law(set, &d->law, &d->orbit, p, d->omega, &target, time, &d->result);

    double lambda[4], lambda_target[4];
    set->to_quaternion(p, lambda);
    set->to_quaternion(target.p, lambda_target);
    d->attitude_error = quaternion_angle_between(lambda, lambda_target);

    double value, limit;
    const char *why = singularity(d, p, &value, &limit);
    if (!why) return FMU_OK;
    fmu_log(instance, FMU_WARNING, "%s (%g > %g) at t = %.6g s; the next step (co-simulation) or the event (model "
            "exchange) ends the run", why, value, limit,
            time);
    return FMU_WARNING;
}

/* The controller holds no continuous state: a step only refuses to leave a
 * singular measured attitude. */
fmu_status controller_step(void *data, double time, double step, const fmu_instance *instance)
{
    (void)step;
    const controller_data *d = data;
    if (!attitude_parameterization_of(d->law_set)) {
        fmu_log(instance, FMU_ERROR, "law = %d is not 1..4", d->law_set);
        return FMU_ERROR;
    }
    double p[4], value, limit;
    if (measured_attitude(d, p, instance) != FMU_OK) return FMU_ERROR;
    const char *why = singularity(d, p, &value, &limit);
    if (!why) return FMU_OK;
    fmu_log(instance, FMU_DISCARD, "%s (%g > %g) at t = %.6g s", why, value, limit, time);
    return FMU_DISCARD;
}

fmu_status controller_event_indicators(const void *data, double time, double indicators[], const fmu_instance *instance)
{
    (void)time;
    const controller_data *d = data;
    double p[4];
    if (measured_attitude(d, p, instance) != FMU_OK) return FMU_ERROR;
    indicators[0] = law_margin(d, p);
    return FMU_OK;
}

/* At the law's limit the run ends (model exchange has no step to discard). */
fmu_status controller_event(void *data, double time, fmu_event *event, const fmu_instance *instance)
{
    const controller_data *d = data;
    double p[4], value = 0.0, limit = 0.0;
    if (measured_attitude(d, p, instance) != FMU_OK) return FMU_ERROR;
    if (law_margin(d, p) > 0.0) return FMU_OK;
    const char *why = singularity(d, p, &value, &limit);
    fmu_log(instance, FMU_WARNING, "%s (%g reaches %g) at t = %.6g s: the run ends", why ? why : "the measured "
            "attitude reaches the limit of the law", value, limit, time);
    event->terminate = 1;
    return FMU_WARNING;
}

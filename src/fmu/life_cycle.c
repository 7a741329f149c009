#include "life_cycle.h"

#include <math.h>
#include <string.h>

#include "rates.h"

fmu_status life_cycle_set_debug_logging(fmu_instance *instance, bool logging_on, size_t n_categories,
                                        const char *const categories[], const char *function)
{
    if (n_categories > 0 && !categories) {
        instance_log(instance, FMU_ERROR, "%s: categories[] is NULL", function);
        return instance_status(instance, FMU_ERROR);
    }
    fmu_status status = FMU_OK;
    unsigned enabled = n_categories == 0 ? (1u << LOG_CATEGORY_COUNT) - 1 : 0;
    for (size_t i = 0; i < n_categories; i++) {
        size_t k = 0;
        while (k < LOG_CATEGORY_COUNT && !(categories[i] && !strcmp(categories[i], LOG_CATEGORY_NAMES[k]))) k++;
        if (k == LOG_CATEGORY_COUNT) {
            instance_log(instance, FMU_WARNING, "%s: unknown log category '%s'", function,
                         categories[i] ? categories[i] : "(null)");
            status = FMU_WARNING;
        } else {
            enabled |= 1u << k;
        }
    }
    instance->logging_on = logging_on;
    instance->debug_categories = enabled;
    return status;
}

fmu_status life_cycle_setup_experiment(fmu_instance *instance, bool tolerance_defined, double tolerance,
                                       double start_time, bool stop_time_defined, double stop_time,
                                       const char *function)
{
    if (tolerance_defined && tolerance == 0.0) {
        /* OMSimulator passes toleranceDefined with tolerance 0, and stops on a warning */
        instance_log(instance, FMU_OK, "%s: tolerance = 0 taken as no tolerance (fixed steps)", function);
        tolerance_defined = false;
    }
    if (tolerance_defined && !(isfinite(tolerance) && tolerance > 0.0 && tolerance < 1.0)) {
        instance_log(instance, FMU_ERROR, "%s: tolerance = %g must lie in (0, 1)", function, tolerance);
        return instance_status(instance, FMU_ERROR);
    }
    if (!isfinite(start_time) || (stop_time_defined && !(isfinite(stop_time) && stop_time >= start_time))) {
        instance_log(instance, FMU_ERROR,
                     "%s: startTime = %g, stopTime = %g: need finite times with stopTime >= startTime", function,
                     start_time, stop_time);
        return instance_status(instance, FMU_ERROR);
    }
    instance->time = start_time;
    instance->relative_tolerance = tolerance_defined ? tolerance : 0.0;
    instance->stop_time_defined = stop_time_defined;
    instance->stop_time = stop_time;
    return FMU_OK;
}

void life_cycle_enter_initialization(fmu_instance *instance)
{
    instance->state = STATE_INITIALIZATION_MODE;
    instance_touch(instance);
}

void life_cycle_reset(fmu_instance *instance)
{
    instance_set_start_values(instance);
    instance->state = STATE_INSTANTIATED;
}

fmu_status life_cycle_exit_initialization(fmu_instance *instance, const char *function)
{
    instance_touch(instance);
    const fmu_status status = instance_update_outputs(instance, function);
    if (status <= FMU_WARNING) {
        instance->state = instance->interface == FMU_MODEL_EXCHANGE ? STATE_EVENT_MODE : STATE_STEP_COMPLETE;
    }
    return status;
}

/* Time points closer than this are the same communication point. */
static double time_tolerance(double time)
{
    return 1e-10 * fmax(1.0, fabs(time));
}

fmu_status life_cycle_do_step(fmu_instance *instance, double time, double step, const char *function)
{
    const double t = time, h = step;
    if (!isfinite(t) || fabs(t - instance->time) > time_tolerance(instance->time)) {
        instance_log(instance, FMU_ERROR, "%s: currentCommunicationPoint = %.17g does not match the FMU time %.17g",
                     function, t, instance->time);
        return instance_status(instance, FMU_ERROR);
    }
    if (!(isfinite(h) && h > 0.0)) {
        instance_log(instance, FMU_ERROR, "%s: communicationStepSize = %g must be > 0", function, h);
        return instance_status(instance, FMU_ERROR);
    }
    if (instance->stop_time_defined && t + h > instance->stop_time + time_tolerance(instance->stop_time)) {
        instance_log(instance, FMU_ERROR, "%s: a step to t = %.17g goes past stopTime = %.17g", function, t + h,
                     instance->stop_time);
        return instance_status(instance, FMU_ERROR);
    }
    const size_t size = instance->model->info->data_size;
    const double start = instance->time;
    memcpy(instance->rollback, instance->data, size);
    const fmu_status status = instance->model->do_step(instance->data, start, h, instance);
    if (status >= FMU_DISCARD) {
        memcpy(instance->data, instance->rollback, size);
        instance_log(instance, status, "%s: step from t = %.6g refused; the FMU stays at t = %.6g", function, start,
                     start);
        if (status == FMU_DISCARD) instance->state = STATE_STEP_FAILED;
        return instance_status(instance, status);
    }
    /* outputs are computed when read, and refused there when not finite */
    instance->time = t + h;
    rates_clear_inputs(instance);
    instance_touch(instance);
    return status;
}

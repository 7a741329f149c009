#include "rates.h"

#include <math.h>

static double *rate_field(fmu_instance *instance, const fmu_variable *v)
{
    return (double *)((char *)instance->data + v->rate_offset);
}

/* The variable of vr[i] when it is of `causality` with a rate and order[i] is 1; NULL after logging. */
static const fmu_variable *rate_variable(fmu_instance *instance, const unsigned vr[], size_t i, const int order[],
                                         fmu_causality causality, const char *function)
{
    const fmu_model_info *info = instance->model->info;
    const char *kind = causality == FMU_INPUT ? "input" : "output";
    if (vr[i] >= info->n_variables) {
        instance_log(instance, FMU_ERROR, "%s: value reference %u is not a variable of %s", function, vr[i],
                     info->model_identifier);
        return NULL;
    }
    const fmu_variable *v = &info->variables[vr[i]];
    if (v->causality != causality || !v->has_rate) {
        instance_log(instance, FMU_ERROR, "%s: %s (value reference %u) is not an %s of %s with a derivative",
                     function, v->name, vr[i], kind, info->model_identifier);
        return NULL;
    }
    if (order[i] != 1) {
        instance_log(instance, FMU_ERROR, "%s: order %d for %s: %s gives first derivatives only (order 1)",
                     function, order[i], v->name, info->model_identifier);
        return NULL;
    }
    return v;
}

static bool arrays_valid(fmu_instance *instance, const unsigned vr[], size_t nvr, const int order[],
                         const void *values, const char *function)
{
    if (nvr == 0 || (vr && order && values)) return true;
    instance_log(instance, FMU_ERROR, "%s: vr[], order[] or value[] is NULL", function);
    return false;
}

fmu_status rates_get_outputs(fmu_instance *instance, const unsigned vr[], size_t nvr, const int order[],
                             double values[], const char *function)
{
    if (!arrays_valid(instance, vr, nvr, order, values, function)) return instance_status(instance, FMU_ERROR);
    for (size_t i = 0; i < nvr; i++) {
        if (!rate_variable(instance, vr, i, order, FMU_OUTPUT, function)) return instance_status(instance, FMU_ERROR);
    }
    if (nvr == 0) return FMU_OK;
    fmu_status status = instance_update_outputs(instance, function);
    if (status > FMU_WARNING) return status;
    if (instance->rates_stale) {
        if (!instance->model->output_rates) {
            instance_log(instance, FMU_ERROR, "%s: %s declares output derivatives but computes none", function,
                         instance->model->info->model_identifier);
            return instance_status(instance, FMU_ERROR);
        }
        const fmu_status rates = instance->model->output_rates(instance->data, instance->time, instance);
        if (rates > FMU_WARNING) {
            instance_log(instance, FMU_ERROR, "%s: the output derivatives cannot be computed at t = %.17g s",
                         function, instance->time);
            return instance_status(instance, FMU_ERROR);
        }
        status = rates > status ? rates : status;
        instance->rates_stale = false;
    }
    for (size_t i = 0; i < nvr; i++) {
        const fmu_variable *v = &instance->model->info->variables[vr[i]];
        values[i] = *rate_field(instance, v);
        if (!isfinite(values[i])) {
            instance_log(instance, FMU_ERROR, "%s: the derivative of %s = %g is not finite at t = %.17g s", function,
                         v->name, values[i], instance->time);
            return instance_status(instance, FMU_ERROR);
        }
    }
    return status;
}

fmu_status rates_set_inputs(fmu_instance *instance, const unsigned vr[], size_t nvr, const int order[],
                            const double values[], const char *function)
{
    if (!arrays_valid(instance, vr, nvr, order, values, function)) return instance_status(instance, FMU_ERROR);
    for (size_t i = 0; i < nvr; i++) {
        const fmu_variable *v = rate_variable(instance, vr, i, order, FMU_INPUT, function);
        if (!v) return instance_status(instance, FMU_ERROR);
        if (!isfinite(values[i])) {
            instance_log(instance, FMU_ERROR, "%s: the derivative of %s = %g is not a finite number", function,
                         v->name, values[i]);
            return instance_status(instance, FMU_ERROR);
        }
    }
    for (size_t i = 0; i < nvr; i++) *rate_field(instance, &instance->model->info->variables[vr[i]]) = values[i];
    return FMU_OK;
}

void rates_clear_inputs(fmu_instance *instance)
{
    const fmu_model_info *info = instance->model->info;
    for (size_t i = 0; i < info->n_variables; i++) {
        const fmu_variable *v = &info->variables[i];
        if (v->causality == FMU_INPUT && v->has_rate) *rate_field(instance, v) = 0.0;
    }
}

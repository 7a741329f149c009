/* Get and set through the model's variable table: the value reference is the
 * table index. A set call checks every value first and changes nothing when
 * one is refused. The edition checks the state machine before calling these. */
#include "variables.h"

#include <math.h>

static const char *type_name(fmu_type type)
{
    switch (type) {
    case FMU_REAL: return "Real";
    case FMU_INTEGER: return "Integer";
    case FMU_BOOLEAN: return "Boolean";
    case FMU_ENUMERATION: return "Enumeration";
    }
    return "unknown";
}

/* The variable of a value reference read through an accessor of `type`
 * (Integer reads Enumerations too), or NULL after logging. */
static const fmu_variable *lookup(fmu_instance *instance, unsigned vr, fmu_type type, const char *function)
{
    const fmu_model_info *info = instance->model->info;
    if (vr < info->n_variables) {
        const fmu_variable *v = &info->variables[vr];
        if (v->type == type || (type == FMU_INTEGER && v->type == FMU_ENUMERATION)) return v;
    }
    instance_log(instance, FMU_ERROR, "%s: value reference %u is not a%s %s variable of %s", function,
                 vr, type == FMU_INTEGER ? "n" : "", type_name(type), info->model_identifier);
    return NULL;
}

static void *field_of(fmu_instance *instance, const fmu_variable *v)
{
    return (char *)instance->data + v->offset;
}

static bool arguments_valid(fmu_instance *instance, const void *vr, size_t nvr, const void *value,
                            const char *function)
{
    if (nvr == 0 || (vr && value)) return true;
    instance_log(instance, FMU_ERROR, "%s: vr[] or value[] is NULL", function);
    return false;
}

static const char *causality_name(fmu_causality causality)
{
    switch (causality) {
    case FMU_PARAMETER: return "a parameter";
    case FMU_INPUT: return "an input";
    case FMU_OUTPUT: return "an output";
    case FMU_LOCAL: return "a local variable";
    }
    return "unknown";
}

/* Fixed parameters before initialization ends; inputs also between steps, in
 * event mode and, Real ones, in continuous-time mode; nothing else. */
static bool settable(fmu_instance *instance, const fmu_variable *v, const char *function)
{
    const unsigned parameter_states = STATE_INSTANTIATED | STATE_INITIALIZATION_MODE;
    const unsigned input_states = parameter_states | STATE_STEP_COMPLETE | STATE_EVENT_MODE |
                                  (v->type == FMU_REAL ? STATE_CONTINUOUS_TIME_MODE : 0u);
    const unsigned allowed = v->causality == FMU_PARAMETER ? parameter_states
                             : v->causality == FMU_INPUT   ? input_states
                                                           : 0u;
    if (instance->state & allowed) return true;
    instance_log(instance, FMU_ERROR, "%s: %s (%s) cannot be set in state %s", function, v->name,
                 causality_name(v->causality), instance_state_name(instance->state));
    return false;
}

static bool reads_derivatives(const fmu_model_info *info, const unsigned vr[], size_t nvr)
{
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] < info->n_variables && info->variables[vr[i]].role == FMU_DERIVATIVE) return true;
    }
    return false;
}

fmu_status variables_get(fmu_instance *instance, const unsigned vr[], size_t nvr, fmu_type type, void *values,
                         const char *function)
{
    if (!arguments_valid(instance, vr, nvr, values, function)) return instance_status(instance, FMU_ERROR);
    if (nvr == 0) return FMU_OK;
    const fmu_status status = reads_derivatives(instance->model->info, vr, nvr)
                                  ? instance_update_derivatives(instance, function)
                                  : instance_update_outputs(instance, function);
    if (status > FMU_WARNING) return status;
    for (size_t i = 0; i < nvr; i++) {
        const fmu_variable *v = lookup(instance, vr[i], type, function);
        if (!v) return instance_status(instance, FMU_ERROR);
        const void *field = field_of(instance, v);
        switch (type) {
        case FMU_REAL: ((double *)values)[i] = *(const double *)field; break;
        case FMU_BOOLEAN: ((int *)values)[i] = *(const int *)field != 0; break;
        default: ((int *)values)[i] = *(const int *)field; break;
        }
    }
    return status;
}

/* Whether a value may be stored in v; logs why not. */
static bool value_acceptable(fmu_instance *instance, const fmu_variable *v, fmu_type type, const void *values,
                             size_t i, const char *function)
{
    if (type == FMU_REAL && !isfinite(((const double *)values)[i])) {
        instance_log(instance, FMU_ERROR, "%s: %s = %g is not a finite number", function, v->name,
                     ((const double *)values)[i]);
        return false;
    }
    const fmu_enum_type *e = v->enum_type;
    if (type == FMU_INTEGER && e) {
        const int value = ((const int *)values)[i];
        if (value < 1 || (size_t)value > e->n_items) {
            instance_log(instance, FMU_ERROR, "%s: %s = %d is not a value of %s (1..%zu)", function, v->name, value,
                         e->name, e->n_items);
            return false;
        }
    }
    return true;
}

fmu_status variables_check(fmu_instance *instance, const unsigned vr[], size_t nvr, fmu_type type,
                           const void *values, const char *function)
{
    if (!arguments_valid(instance, vr, nvr, values, function)) return instance_status(instance, FMU_ERROR);
    for (size_t i = 0; i < nvr; i++) {
        const fmu_variable *v = lookup(instance, vr[i], type, function);
        if (!v || !settable(instance, v, function) || !value_acceptable(instance, v, type, values, i, function)) {
            return instance_status(instance, FMU_ERROR);
        }
    }
    return FMU_OK;
}

fmu_status variables_set(fmu_instance *instance, const unsigned vr[], size_t nvr, fmu_type type,
                         const void *values, const char *function)
{
    const fmu_status checked = variables_check(instance, vr, nvr, type, values, function);
    if (checked != FMU_OK) return checked;
    for (size_t i = 0; i < nvr; i++) {
        void *field = field_of(instance, &instance->model->info->variables[vr[i]]);
        switch (type) {
        case FMU_REAL: *(double *)field = ((const double *)values)[i]; break;
        case FMU_BOOLEAN: *(int *)field = ((const int *)values)[i] != 0; break;
        default: *(int *)field = ((const int *)values)[i]; break;
        }
    }
    if (nvr > 0) instance_touch(instance);
    return FMU_OK;
}

fmu_status variables_refuse_strings(fmu_instance *instance, const unsigned vr[], size_t nvr, const void *values,
                                    const char *function)
{
    if (!arguments_valid(instance, vr, nvr, values, function)) return instance_status(instance, FMU_ERROR);
    if (nvr == 0) return FMU_OK;
    instance_log(instance, FMU_ERROR, "%s: value reference %u: this FMU has no String variables", function, vr[0]);
    return instance_status(instance, FMU_ERROR);
}

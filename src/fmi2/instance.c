/* Log messages are formatted here. On Windows with MinGW-w64 every printf
 * function is MinGW's C99 one (whatever the MinGW-w64 version), not msvcrt's,
 * which writes 1e-005, 1.#QNAN and 1.#INF (and knows no %zu before Vista). */
#define __USE_MINGW_ANSI_STDIO 1

#include "instance.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

fmu_instance *instance_create(const fmu_model *model, const char *name, fmi2CallbackLogger logger,
                              fmi2ComponentEnvironment environment, bool logging_on)
{
    fmu_instance *instance = calloc(1, sizeof *instance);
    if (!instance) return NULL;
    instance->model = model;
    instance->logger = logger;
    instance->environment = environment;
    instance->logging_on = logging_on;
    instance->debug_categories = LOG_DEBUG;
    instance->state = STATE_INSTANTIATED;
    instance->name = malloc(strlen(name) + 1);
    instance->data = calloc(1, model->info->data_size);
    instance->rollback = calloc(1, model->info->data_size);
    if (!instance->name || !instance->data || !instance->rollback) {
        instance_free(instance);
        return NULL;
    }
    strcpy(instance->name, name);
    instance_set_start_values(instance);
    return instance;
}

void instance_free(fmu_instance *instance)
{
    if (!instance) return;
    for (size_t i = 0; i < instance->n_saved_states; i++) free(instance->saved_states[i]);
    free(instance->saved_states);
    free(instance->rollback);
    free(instance->data);
    free(instance->name);
    free(instance);
}

void instance_set_start_values(fmu_instance *instance)
{
    const fmu_model_info *info = instance->model->info;
    memset(instance->data, 0, info->data_size);
    for (size_t i = 0; i < info->n_variables; i++) {
        const fmu_variable *v = &info->variables[i];
        char *field = (char *)instance->data + v->offset;
        if (v->type == FMU_REAL) {
            *(double *)field = v->start;
        } else {
            *(int *)field = (int)v->start;
        }
    }
    instance->time = 0.0;
    instance->stop_time_defined = false;
    instance->outputs_stale = true;
}

const char *instance_state_name(instance_state state)
{
    switch (state) {
    case STATE_START_AND_END: return "startAndEnd";
    case STATE_INSTANTIATED: return "instantiated";
    case STATE_INITIALIZATION_MODE: return "initializationMode";
    case STATE_STEP_COMPLETE: return "stepComplete";
    case STATE_STEP_IN_PROGRESS: return "stepInProgress";
    case STATE_STEP_FAILED: return "stepFailed";
    case STATE_STEP_CANCELED: return "stepCanceled";
    case STATE_TERMINATED: return "terminated";
    case STATE_ERROR: return "error";
    case STATE_FATAL: return "fatal";
    }
    return "unknown";
}

bool instance_allows(fmu_instance *instance, unsigned allowed_states, const char *function)
{
    if (!instance) return false;
    if (instance->state & allowed_states) return true;
    instance_log(instance, fmi2Error, "%s: illegal call in state %s", function,
                 instance_state_name(instance->state));
    return false;
}

fmi2Status instance_status(fmu_instance *instance, fmu_status status)
{
    switch (status) {
    case FMU_OK: return fmi2OK;
    case FMU_WARNING: return fmi2Warning;
    case FMU_DISCARD: return fmi2Discard;
    case FMU_ERROR: break;
    }
    instance->state = STATE_ERROR;
    return fmi2Error;
}

/* False, after logging the first one, when an output is NaN or infinite: finite
 * inputs and parameters can still overflow a model (a torque of 1e300 N.m). */
static bool outputs_finite(const fmu_instance *instance, const char *function)
{
    const fmu_model_info *info = instance->model->info;
    for (size_t i = 0; i < info->n_variables; i++) {
        const fmu_variable *v = &info->variables[i];
        if (v->causality != FMU_OUTPUT || v->type != FMU_REAL) continue;
        const double value = *(const double *)((const char *)instance->data + v->offset);
        if (!isfinite(value)) {
            instance_log(instance, fmi2Error, "%s: output %s = %g is not finite: the inputs or parameters "
                         "overflow %s", function, v->name, value, info->model_identifier);
            return false;
        }
    }
    return true;
}

fmi2Status instance_update_outputs(fmu_instance *instance, const char *function)
{
    if (!instance->outputs_stale) return fmi2OK;
    const fmu_model *model = instance->model;
    fmu_status status = FMU_OK;
    if (instance->state == STATE_INITIALIZATION_MODE) {
        status = model->start(instance->data, instance->time, instance);
    }
    if (status <= FMU_WARNING) {
        const fmu_status outputs = model->calculate_outputs(instance->data, instance->time, instance);
        status = outputs > status ? outputs : status;
    }
    if (status > FMU_WARNING) {
        instance_log(instance, fmi2Error, "%s: the outputs cannot be computed", function);
        return instance_status(instance, FMU_ERROR);
    }
    if (!outputs_finite(instance, function)) return instance_status(instance, FMU_ERROR);
    instance->outputs_stale = false;
    return instance_status(instance, status);
}

static bool category_enabled(const fmu_instance *instance, fmi2Status status)
{
    switch (status) {
    case fmi2OK:
    case fmi2Pending: return instance->logging_on && (instance->debug_categories & LOG_DEBUG);
    default: return true; /* warnings, discards and errors always reach the logger */
    }
}

static const char *category_of(fmi2Status status)
{
    switch (status) {
    case fmi2Warning: return LOG_CATEGORY_NAMES[0];
    case fmi2Discard: return LOG_CATEGORY_NAMES[1];
    case fmi2Error:
    case fmi2Fatal: return LOG_CATEGORY_NAMES[2];
    default: return LOG_CATEGORY_NAMES[3];
    }
}

/* The logger takes a printf format: every '%' of the text is doubled. */
static void escape_percent(const char *text, char *out, size_t size)
{
    size_t n = 0;
    for (; *text && n + 2 < size; text++) {
        if (*text == '%') out[n++] = '%';
        out[n++] = *text;
    }
    out[n] = '\0';
}

static void instance_log_va(const fmu_instance *instance, fmi2Status status, const char *format,
                            va_list args)
{
    if (!instance->logger || !category_enabled(instance, status)) return;
    char message[1024], escaped[2048];
    vsnprintf(message, sizeof message, format, args);
    escape_percent(message, escaped, sizeof escaped);
    instance->logger(instance->environment, instance->name, status, category_of(status), escaped);
}

void instance_log(const fmu_instance *instance, fmi2Status status, const char *format, ...)
{
    va_list args;
    va_start(args, format);
    instance_log_va(instance, status, format, args);
    va_end(args);
}

void fmu_log(const fmu_instance *instance, fmu_status status, const char *format, ...)
{
    static const fmi2Status fmi_status[] = {fmi2OK, fmi2Warning, fmi2Discard, fmi2Error};
    va_list args;
    va_start(args, format);
    instance_log_va(instance, fmi_status[status], format, args);
    va_end(args);
}

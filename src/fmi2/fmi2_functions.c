/* The FMI 2.0 co-simulation functions: life cycle, stepping and status.
 * Each function runs only in the states the standard allows; any other call
 * returns fmi2Error, logs "<function>: illegal call in state <state>" and
 * changes nothing. Every other fmi2Error moves the instance to the error state. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "instance.h"

#define ALL_INITIALIZED (STATE_STEP_COMPLETE | STATE_STEP_FAILED | STATE_STEP_CANCELED | \
                         STATE_TERMINATED | STATE_ERROR)
#define MASK_SET_DEBUG_LOGGING (STATE_INSTANTIATED | STATE_INITIALIZATION_MODE | \
                                STATE_STEP_IN_PROGRESS | ALL_INITIALIZED)
#define MASK_RESET (STATE_INSTANTIATED | STATE_INITIALIZATION_MODE | ALL_INITIALIZED)
#define MASK_TERMINATE (STATE_STEP_COMPLETE | STATE_STEP_FAILED)
#define MASK_GET_STATUS (STATE_STEP_COMPLETE | STATE_STEP_IN_PROGRESS | STATE_STEP_FAILED | \
                         STATE_TERMINATED)
#define MASK_DERIVATIVES_IN (STATE_INSTANTIATED | STATE_INITIALIZATION_MODE | STATE_STEP_COMPLETE)
#define MASK_DERIVATIVES_OUT ALL_INITIALIZED
#define MASK_DIRECTIONAL (STATE_INITIALIZATION_MODE | ALL_INITIALIZED)

#define INSTANCE ((fmu_instance *)c)
#define REQUIRE_STATE(MASK, NAME) \
    if (!instance_allows(INSTANCE, (MASK), (NAME))) return fmi2Error

/* Time points closer than this are the same communication point. */
static double time_tolerance(double time)
{
    return 1e-10 * fmax(1.0, fabs(time));
}

static void log_before_instance(const fmi2CallbackFunctions *functions, fmi2String name,
                                const char *message)
{
    if (functions->logger) {
        functions->logger(functions->componentEnvironment, name ? name : "", fmi2Error,
                          "logStatusError", message);
    }
}

const char *fmi2GetTypesPlatform(void)
{
    return fmi2TypesPlatform;
}

const char *fmi2GetVersion(void)
{
    return fmi2Version;
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    REQUIRE_STATE(MASK_SET_DEBUG_LOGGING, "fmi2SetDebugLogging");
    if (nCategories > 0 && !categories) {
        instance_log(INSTANCE, fmi2Error, "fmi2SetDebugLogging: categories[] is NULL");
        return instance_status(INSTANCE, FMU_ERROR);
    }
    fmi2Status status = fmi2OK;
    unsigned enabled = nCategories == 0 ? (1u << LOG_CATEGORY_COUNT) - 1 : 0;
    for (size_t i = 0; i < nCategories; i++) {
        size_t k = 0;
        while (k < LOG_CATEGORY_COUNT && !(categories[i] && !strcmp(categories[i], LOG_CATEGORY_NAMES[k]))) k++;
        if (k == LOG_CATEGORY_COUNT) {
            instance_log(INSTANCE, fmi2Warning, "fmi2SetDebugLogging: unknown log category '%s'",
                         categories[i] ? categories[i] : "(null)");
            status = fmi2Warning;
        } else {
            enabled |= 1u << k;
        }
    }
    INSTANCE->logging_on = loggingOn != fmi2False;
    INSTANCE->debug_categories = enabled;
    return status;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    (void)fmuResourceLocation;
    (void)visible;
    const fmu_model_info *info = FMU_MODEL.info;
    if (!functions) return NULL;
    if (!instanceName || !*instanceName) {
        log_before_instance(functions, instanceName, "fmi2Instantiate: instanceName is empty");
        return NULL;
    }
    if (fmuType != fmi2CoSimulation) {
        log_before_instance(functions, instanceName,
                            "fmi2Instantiate: this FMU supports co-simulation only (fmuType = fmi2CoSimulation)");
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, info->guid) != 0) {
        char message[200];
        snprintf(message, sizeof message, "fmi2Instantiate: fmuGUID does not match %s, the GUID of %s",
                 info->guid, info->model_identifier);
        log_before_instance(functions, instanceName, message);
        return NULL;
    }
    fmu_instance *instance = instance_create(&FMU_MODEL, instanceName, functions->logger,
                                             functions->componentEnvironment, loggingOn != fmi2False);
    if (!instance) {
        log_before_instance(functions, instanceName, "fmi2Instantiate: out of memory");
        return NULL;
    }
    instance_log(instance, fmi2OK, "fmi2Instantiate: %s %s", info->model_identifier, info->guid);
    return instance;
}

void fmi2FreeInstance(fmi2Component c)
{
    instance_free(INSTANCE);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    (void)toleranceDefined;
    (void)tolerance;
    REQUIRE_STATE(STATE_INSTANTIATED, "fmi2SetupExperiment");
    if (!isfinite(startTime) || (stopTimeDefined && !(isfinite(stopTime) && stopTime >= startTime))) {
        instance_log(INSTANCE, fmi2Error,
                     "fmi2SetupExperiment: startTime = %g, stopTime = %g: need finite times with stopTime >= startTime",
                     startTime, stopTime);
        return instance_status(INSTANCE, FMU_ERROR);
    }
    INSTANCE->time = startTime;
    INSTANCE->stop_time_defined = stopTimeDefined != fmi2False;
    INSTANCE->stop_time = stopTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    REQUIRE_STATE(STATE_INSTANTIATED, "fmi2EnterInitializationMode");
    INSTANCE->state = STATE_INITIALIZATION_MODE;
    INSTANCE->outputs_stale = true;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    REQUIRE_STATE(STATE_INITIALIZATION_MODE, "fmi2ExitInitializationMode");
    INSTANCE->outputs_stale = true;
    const fmi2Status status = instance_update_outputs(INSTANCE, "fmi2ExitInitializationMode");
    if (status <= fmi2Warning) INSTANCE->state = STATE_STEP_COMPLETE;
    return status;
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    REQUIRE_STATE(MASK_TERMINATE, "fmi2Terminate");
    INSTANCE->state = STATE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    REQUIRE_STATE(MASK_RESET, "fmi2Reset");
    instance_set_start_values(INSTANCE);
    INSTANCE->state = STATE_INSTANTIATED;
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE_STATE(STATE_STEP_COMPLETE, "fmi2DoStep");
    fmu_instance *instance = INSTANCE;
    const double t = currentCommunicationPoint, h = communicationStepSize;
    if (!isfinite(t) || fabs(t - instance->time) > time_tolerance(instance->time)) {
        instance_log(instance, fmi2Error,
                     "fmi2DoStep: currentCommunicationPoint = %.17g does not match the FMU time %.17g",
                     t, instance->time);
        return instance_status(instance, FMU_ERROR);
    }
    if (!(isfinite(h) && h > 0.0)) {
        instance_log(instance, fmi2Error, "fmi2DoStep: communicationStepSize = %g must be > 0", h);
        return instance_status(instance, FMU_ERROR);
    }
    if (instance->stop_time_defined && t + h > instance->stop_time + time_tolerance(instance->stop_time)) {
        instance_log(instance, fmi2Error, "fmi2DoStep: a step to t = %.17g goes past stopTime = %.17g",
                     t + h, instance->stop_time);
        return instance_status(instance, FMU_ERROR);
    }
    const size_t size = instance->model->info->data_size;
    const double start = instance->time;
    memcpy(instance->rollback, instance->data, size);
    const fmu_status status = instance->model->do_step(instance->data, start, h, instance);
    if (status >= FMU_DISCARD) {
        memcpy(instance->data, instance->rollback, size);
        instance_log(instance, status == FMU_DISCARD ? fmi2Discard : fmi2Error,
                     "fmi2DoStep: step from t = %.6g refused; the FMU stays at t = %.6g", start, start);
        if (status == FMU_DISCARD) instance->state = STATE_STEP_FAILED;
        return instance_status(instance, status);
    }
    /* outputs are computed when read, and refused there when not finite */
    instance->time = t + h;
    instance->outputs_stale = true;
    return instance_status(instance, status);
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    /* steps are synchronous: stepInProgress is never reached */
    REQUIRE_STATE(STATE_STEP_IN_PROGRESS, "fmi2CancelStep");
    return fmi2Error;
}

static fmi2Status status_not_available(fmu_instance *instance, const char *function, int kind)
{
    instance_log(instance, fmi2Discard, "%s: status kind %d is not available", function, kind);
    return fmi2Discard;
}

static bool null_argument(fmu_instance *instance, const void *pointer, const char *function,
                          const char *argument)
{
    if (pointer) return false;
    instance_log(instance, fmi2Error, "%s: %s is NULL", function, argument);
    instance_status(instance, FMU_ERROR);
    return true;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    REQUIRE_STATE(MASK_GET_STATUS, "fmi2GetStatus");
    if (null_argument(INSTANCE, value, "fmi2GetStatus", "value")) return fmi2Error;
    return status_not_available(INSTANCE, "fmi2GetStatus", (int)s);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    REQUIRE_STATE(MASK_GET_STATUS, "fmi2GetRealStatus");
    if (null_argument(INSTANCE, value, "fmi2GetRealStatus", "value")) return fmi2Error;
    if (s != fmi2LastSuccessfulTime) return status_not_available(INSTANCE, "fmi2GetRealStatus", (int)s);
    *value = INSTANCE->time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    REQUIRE_STATE(MASK_GET_STATUS, "fmi2GetIntegerStatus");
    if (null_argument(INSTANCE, value, "fmi2GetIntegerStatus", "value")) return fmi2Error;
    return status_not_available(INSTANCE, "fmi2GetIntegerStatus", (int)s);
}

/* After a discarded step the model cannot go on (a singular attitude):
 * fmi2Terminated is true in stepFailed. */
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    REQUIRE_STATE(MASK_GET_STATUS, "fmi2GetBooleanStatus");
    if (null_argument(INSTANCE, value, "fmi2GetBooleanStatus", "value")) return fmi2Error;
    if (s != fmi2Terminated) return status_not_available(INSTANCE, "fmi2GetBooleanStatus", (int)s);
    *value = INSTANCE->state == STATE_STEP_FAILED ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    REQUIRE_STATE(MASK_GET_STATUS, "fmi2GetStringStatus");
    if (null_argument(INSTANCE, value, "fmi2GetStringStatus", "value")) return fmi2Error;
    return status_not_available(INSTANCE, "fmi2GetStringStatus", (int)s);
}

static fmi2Status not_supported(fmu_instance *instance, const char *function, const char *capability)
{
    instance_log(instance, fmi2Error, "%s: not supported (%s = false)", function, capability);
    return instance_status(instance, FMU_ERROR);
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    REQUIRE_STATE(MASK_DERIVATIVES_IN, "fmi2SetRealInputDerivatives");
    return not_supported(INSTANCE, "fmi2SetRealInputDerivatives", "canInterpolateInputs");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    REQUIRE_STATE(MASK_DERIVATIVES_OUT, "fmi2GetRealOutputDerivatives");
    return not_supported(INSTANCE, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder > 0");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    (void)vUnknown_ref, (void)nUnknown, (void)vKnown_ref, (void)nKnown, (void)dvKnown, (void)dvUnknown;
    REQUIRE_STATE(MASK_DIRECTIONAL, "fmi2GetDirectionalDerivative");
    return not_supported(INSTANCE, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative");
}

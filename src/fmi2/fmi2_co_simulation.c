/* The FMI 2.0 functions of co-simulation: stepping, status and the input and
 * output derivatives of rates.c. */
#include <math.h>
#include <string.h>

#include "fmi2_layer.h"
#include "rates.h"

/* Time points closer than this are the same communication point. */
static double time_tolerance(double time)
{
    return 1e-10 * fmax(1.0, fabs(time));
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE_STATE(FMI2_DO_STEP);
    fmu_instance *instance = INSTANCE;
    const double t = currentCommunicationPoint, h = communicationStepSize;
    if (!isfinite(t) || fabs(t - instance->time) > time_tolerance(instance->time)) {
        instance_log(instance, FMU_ERROR,
                     "fmi2DoStep: currentCommunicationPoint = %.17g does not match the FMU time %.17g",
                     t, instance->time);
        return fmi2_status(instance_status(instance, FMU_ERROR));
    }
    if (!(isfinite(h) && h > 0.0)) {
        instance_log(instance, FMU_ERROR, "fmi2DoStep: communicationStepSize = %g must be > 0", h);
        return fmi2_status(instance_status(instance, FMU_ERROR));
    }
    if (instance->stop_time_defined && t + h > instance->stop_time + time_tolerance(instance->stop_time)) {
        instance_log(instance, FMU_ERROR, "fmi2DoStep: a step to t = %.17g goes past stopTime = %.17g",
                     t + h, instance->stop_time);
        return fmi2_status(instance_status(instance, FMU_ERROR));
    }
    const size_t size = instance->model->info->data_size;
    const double start = instance->time;
    memcpy(instance->rollback, instance->data, size);
    const fmu_status status = instance->model->do_step(instance->data, start, h, instance);
    if (status >= FMU_DISCARD) {
        memcpy(instance->data, instance->rollback, size);
        instance_log(instance, status,
                     "fmi2DoStep: step from t = %.6g refused; the FMU stays at t = %.6g", start, start);
        if (status == FMU_DISCARD) instance->state = STATE_STEP_FAILED;
        return fmi2_status(instance_status(instance, status));
    }
    /* outputs are computed when read, and refused there when not finite */
    instance->time = t + h;
    rates_clear_inputs(instance);
    instance_touch(instance);
    return fmi2_status(status);
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    /* steps are synchronous: stepInProgress is never reached */
    REQUIRE_STATE(FMI2_CANCEL_STEP);
    return fmi2Error;
}

static fmi2Status status_not_available(fmu_instance *instance, const char *function, int kind)
{
    instance_log(instance, FMU_DISCARD, "%s: status kind %d is not available", function, kind);
    return fmi2Discard;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    REQUIRE_STATE(FMI2_GET_STATUS);
    if (instance_null_argument(INSTANCE, value, NAME_OF(FMI2_GET_STATUS), "value")) return fmi2Error;
    return status_not_available(INSTANCE, "fmi2GetStatus", (int)s);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    REQUIRE_STATE(FMI2_GET_REAL_STATUS);
    if (instance_null_argument(INSTANCE, value, NAME_OF(FMI2_GET_REAL_STATUS), "value")) return fmi2Error;
    if (s != fmi2LastSuccessfulTime) return status_not_available(INSTANCE, "fmi2GetRealStatus", (int)s);
    *value = INSTANCE->time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    REQUIRE_STATE(FMI2_GET_INTEGER_STATUS);
    if (instance_null_argument(INSTANCE, value, NAME_OF(FMI2_GET_INTEGER_STATUS), "value")) return fmi2Error;
    return status_not_available(INSTANCE, "fmi2GetIntegerStatus", (int)s);
}

/* After a discarded step the model cannot go on (a singular attitude):
 * fmi2Terminated is true in stepFailed. */
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    REQUIRE_STATE(FMI2_GET_BOOLEAN_STATUS);
    if (instance_null_argument(INSTANCE, value, NAME_OF(FMI2_GET_BOOLEAN_STATUS), "value")) return fmi2Error;
    if (s != fmi2Terminated) return status_not_available(INSTANCE, "fmi2GetBooleanStatus", (int)s);
    *value = INSTANCE->state == STATE_STEP_FAILED ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    REQUIRE_STATE(FMI2_GET_STRING_STATUS);
    if (instance_null_argument(INSTANCE, value, NAME_OF(FMI2_GET_STRING_STATUS), "value")) return fmi2Error;
    return status_not_available(INSTANCE, "fmi2GetStringStatus", (int)s);
}

_Static_assert(sizeof(fmi2Integer) == sizeof(int), "fmi2Integer is the core's int");

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    REQUIRE_STATE(FMI2_SET_REAL_INPUT_DERIVATIVES);
    return fmi2_status(rates_set_inputs(INSTANCE, vr, nvr, order, value, NAME_OF(FMI2_SET_REAL_INPUT_DERIVATIVES)));
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    REQUIRE_STATE(FMI2_GET_REAL_OUTPUT_DERIVATIVES);
    return fmi2_status(rates_get_outputs(INSTANCE, vr, nvr, order, value, NAME_OF(FMI2_GET_REAL_OUTPUT_DERIVATIVES)));
}

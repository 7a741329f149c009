/* The FMI 2.0 functions of co-simulation: stepping, status and input and
 * output derivatives (rates.c). */
#include "fmi2_layer.h"
#include "life_cycle.h"
#include "rates.h"

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE_STATE(FMI2_DO_STEP);
    return fmi2_status(life_cycle_do_step(INSTANCE, currentCommunicationPoint, communicationStepSize,
                                          NAME_OF(FMI2_DO_STEP)));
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

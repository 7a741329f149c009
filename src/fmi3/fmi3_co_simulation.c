/* The FMI 3.0 functions of co-simulation: a step reports natively what FMI
 * 2.0 reports through fmi2GetBooleanStatus: a discarded step (a singular
 * attitude) ends the run (terminateSimulation) with the FMU still at the
 * step's start (lastSuccessfulTime). No event mode, no early return.
 * fmi3GetOutputDerivatives gives the output derivatives of rates.h for whole
 * variables, scalar or array (arrays.h). FMI 3.0 has no input derivatives: the
 * inputs hold over a step (their rates stay 0). */
#include "arrays.h"
#include "fmi3_extra_variables.h"
#include "fmi3_layer.h"
#include "life_cycle.h"
#include "rates.h"

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE_STATE(FMI3_DO_STEP);
    const char *function = NAME_OF(FMI3_DO_STEP);
    if (instance_null_argument(INSTANCE, eventHandlingNeeded, function, "eventHandlingNeeded") ||
        instance_null_argument(INSTANCE, terminateSimulation, function, "terminateSimulation") ||
        instance_null_argument(INSTANCE, earlyReturn, function, "earlyReturn") ||
        instance_null_argument(INSTANCE, lastSuccessfulTime, function, "lastSuccessfulTime")) {
        return fmi3Error;
    }
    const fmu_status status = life_cycle_do_step(INSTANCE, currentCommunicationPoint, communicationStepSize,
                                                 function);
    *eventHandlingNeeded = fmi3False;
    *terminateSimulation = status == FMU_DISCARD ? fmi3True : fmi3False;
    *earlyReturn = fmi3False;
    *lastSuccessfulTime = INSTANCE->time;
    return fmi3_status(status);
}

/* Only with event mode (hasEventMode = false): never legal. */
fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    REQUIRE_STATE(FMI3_ENTER_STEP_MODE);
    return fmi3Error;
}

/* The number of values of variable vr, one per element; 0 after logging when
 * vr names no Float64 variable of the table. Whether it is an output with a
 * derivative, and the order, rates.c checks. */
static size_t derivative_values(fmu_instance *instance, fmi3ValueReference vr, const char *function)
{
    const fmu_model_info *info = instance->model->info;
    const size_t length = array_length(info, vr);
    if (length == 0) {
        const bool event_indicators = info->n_event_indicators > 0 && vr == fmi3_event_indicators_vr(info);
        const char *beyond = vr == fmi3_time_vr(info) ? "time" : event_indicators ? "eventIndicators" : NULL;
        if (beyond) {
            instance_log(instance, FMU_ERROR, "%s: %s (value reference %u) is not an output of %s with a derivative",
                         function, beyond, vr, info->model_identifier);
        } else {
            instance_log(instance, FMU_ERROR, "%s: value reference %u is not a variable of %s", function, vr,
                         info->model_identifier);
        }
        return 0;
    }
    if (info->variables[vr].type != FMU_REAL) {
        char name[128];
        array_base_name(info->variables[vr].name, name, sizeof name);
        instance_log(instance, FMU_ERROR, "%s: %s (value reference %u) is not a Float64 variable of %s", function,
                     name, vr, info->model_identifier);
        return 0;
    }
    return length;
}

/* False, after logging, unless the arrays are there and the value references name nValues values. */
static bool derivative_arguments_valid(fmu_instance *instance, const fmi3ValueReference vrs[], size_t nvr,
                                       const fmi3Int32 orders[], const fmi3Float64 values[], size_t n_values,
                                       const char *function)
{
    if (nvr > 0 && (!vrs || !orders || !values)) {
        instance_log(instance, FMU_ERROR, "%s: valueReferences[], orders[] or values[] is NULL", function);
        return false;
    }
    size_t total = 0;
    for (size_t k = 0; k < nvr; k++) {
        const size_t n = derivative_values(instance, vrs[k], function);
        if (n == 0) return false;
        total += n;
    }
    if (total == n_values) return true;
    instance_log(instance, FMU_ERROR, "%s: nValues = %zu, but the %zu value references name %zu values", function,
                 n_values, nvr, total);
    return false;
}

/* values: the derivative of order orders[k] of every element of valueReferences[k], k after k
 * (FMI 3.0, Getting Derivatives of Continuous Outputs). */
fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[], fmi3Float64 values[],
                                    size_t nValues)
{
    REQUIRE_STATE(FMI3_GET_OUTPUT_DERIVATIVES);
    const char *function = NAME_OF(FMI3_GET_OUTPUT_DERIVATIVES);
    if (!derivative_arguments_valid(INSTANCE, valueReferences, nValueReferences, orders, values, nValues, function)) {
        return fmi3_status(instance_status(INSTANCE, FMU_ERROR));
    }
    fmu_status status = FMU_OK;
    for (size_t k = 0, offset = 0; k < nValueReferences; k++) {
        const size_t n = array_length(INSTANCE->model->info, valueReferences[k]);
        unsigned elements[ARRAY_MAX_ELEMENTS];
        int element_orders[ARRAY_MAX_ELEMENTS];
        for (size_t e = 0; e < n; e++) {
            elements[e] = valueReferences[k] + (unsigned)e;
            element_orders[e] = orders[k];
        }
        const fmu_status got = rates_get_outputs(INSTANCE, elements, n, element_orders, values + offset, function);
        if (got > FMU_WARNING) return fmi3_status(got);
        if (got > status) status = got;
        offset += n;
    }
    return fmi3_status(status);
}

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

/* False, after logging, unless the arrays are there and valueReferences[]
 * name Float64 variables of the table of nValues values together (fmi3_variables.c).
 * Whether each is an output with a derivative, and the order, rates.c checks. */
static bool derivative_arguments_valid(fmu_instance *instance, const fmi3ValueReference vrs[], size_t nvr,
                                       const fmi3Int32 orders[], const fmi3Float64 values[], size_t n_values,
                                       const char *function)
{
    if (nvr > 0 && !orders) {
        instance_log(instance, FMU_ERROR, "%s: orders[] is NULL", function);
        return false;
    }
    if (!fmi3_float64_arguments_valid(instance, vrs, nvr, values, n_values, function)) return false;
    const fmu_model_info *info = instance->model->info;
    for (size_t k = 0; k < nvr; k++) {
        if (vrs[k] < info->n_variables) continue;
        instance_log(instance, FMU_ERROR, "%s: %s (value reference %u) is not an output of %s with a derivative",
                     function, vrs[k] == fmi3_time_vr(info) ? "time" : "eventIndicators", vrs[k],
                     info->model_identifier);
        return false;
    }
    return true;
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

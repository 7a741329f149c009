/* The FMI 3.0 functions of co-simulation: a step reports natively what FMI
 * 2.0 reports through fmi2GetBooleanStatus: a discarded step (a singular
 * attitude) ends the run (terminateSimulation) with the FMU still at the
 * step's start (lastSuccessfulTime). No event mode, no early return. */
#include "fmi3_layer.h"
#include "life_cycle.h"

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

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[], fmi3Float64 values[],
                                    size_t nValues)
{
    (void)valueReferences, (void)nValueReferences, (void)orders, (void)values, (void)nValues;
    REQUIRE_STATE(FMI3_GET_OUTPUT_DERIVATIVES);
    return fmi3_not_supported(INSTANCE, NAME_OF(FMI3_GET_OUTPUT_DERIVATIVES), "maxOutputDerivativeOrder = 0");
}

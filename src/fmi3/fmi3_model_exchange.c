/* The FMI 3.0 functions of model exchange on the continuous states of
 * continuous_states.c: the same states, derivatives and event indicators as
 * FMI 2.0's. */
#include "fmi3_layer.h"
#include "continuous_states.h"

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance)
{
    REQUIRE_STATE(FMI3_ENTER_CONTINUOUS_TIME_MODE);
    INSTANCE->state = STATE_CONTINUOUS_TIME_MODE;
    return fmi3OK;
}

/* One update makes the discrete part consistent (discreteStatesNeedUpdate
 * false); the model has no time events. */
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime)
{
    REQUIRE_STATE(FMI3_UPDATE_DISCRETE_STATES);
    const char *function = NAME_OF(FMI3_UPDATE_DISCRETE_STATES);
    if (instance_null_argument(INSTANCE, discreteStatesNeedUpdate, function, "discreteStatesNeedUpdate") ||
        instance_null_argument(INSTANCE, terminateSimulation, function, "terminateSimulation") ||
        instance_null_argument(INSTANCE, nominalsOfContinuousStatesChanged, function,
                               "nominalsOfContinuousStatesChanged") ||
        instance_null_argument(INSTANCE, valuesOfContinuousStatesChanged, function,
                               "valuesOfContinuousStatesChanged") ||
        instance_null_argument(INSTANCE, nextEventTimeDefined, function, "nextEventTimeDefined") ||
        instance_null_argument(INSTANCE, nextEventTime, function, "nextEventTime")) {
        return fmi3Error;
    }
    fmu_event event;
    const fmu_status status = states_update_at_event(INSTANCE, &event, function);
    *discreteStatesNeedUpdate = fmi3False;
    *terminateSimulation = event.terminate ? fmi3True : fmi3False;
    *nominalsOfContinuousStatesChanged = fmi3False;
    *valuesOfContinuousStatesChanged = event.states_changed ? fmi3True : fmi3False;
    *nextEventTimeDefined = fmi3False;
    *nextEventTime = 0.0;
    return fmi3_status(status);
}

/* Nothing to do after a step (needsCompletedIntegratorStep = false). */
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE_STATE(FMI3_COMPLETED_INTEGRATOR_STEP);
    const char *function = NAME_OF(FMI3_COMPLETED_INTEGRATOR_STEP);
    if (instance_null_argument(INSTANCE, enterEventMode, function, "enterEventMode") ||
        instance_null_argument(INSTANCE, terminateSimulation, function, "terminateSimulation")) {
        return fmi3Error;
    }
    *enterEventMode = fmi3False;
    *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time)
{
    REQUIRE_STATE(FMI3_SET_TIME);
    return fmi3_status(states_set_time(INSTANCE, time, NAME_OF(FMI3_SET_TIME)));
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    REQUIRE_STATE(FMI3_SET_CONTINUOUS_STATES);
    return fmi3_status(states_set(INSTANCE, continuousStates, nContinuousStates, NAME_OF(FMI3_SET_CONTINUOUS_STATES)));
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates)
{
    REQUIRE_STATE(FMI3_GET_CONTINUOUS_STATE_DERIVATIVES);
    return fmi3_status(states_get_derivatives(INSTANCE, derivatives, nContinuousStates,
                                              NAME_OF(FMI3_GET_CONTINUOUS_STATE_DERIVATIVES)));
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators)
{
    REQUIRE_STATE(FMI3_GET_EVENT_INDICATORS);
    return fmi3_status(states_get_event_indicators(INSTANCE, eventIndicators, nEventIndicators,
                                                   NAME_OF(FMI3_GET_EVENT_INDICATORS)));
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[], size_t nContinuousStates)
{
    REQUIRE_STATE(FMI3_GET_CONTINUOUS_STATES);
    return fmi3_status(states_get(INSTANCE, continuousStates, nContinuousStates, NAME_OF(FMI3_GET_CONTINUOUS_STATES)));
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nContinuousStates)
{
    REQUIRE_STATE(FMI3_GET_NOMINALS_OF_CONTINUOUS_STATES);
    return fmi3_status(states_get_nominals(INSTANCE, nominals, nContinuousStates,
                                           NAME_OF(FMI3_GET_NOMINALS_OF_CONTINUOUS_STATES)));
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators)
{
    REQUIRE_STATE(FMI3_GET_NUMBER_OF_EVENT_INDICATORS);
    if (instance_null_argument(INSTANCE, nEventIndicators, NAME_OF(FMI3_GET_NUMBER_OF_EVENT_INDICATORS),
                               "nEventIndicators")) {
        return fmi3Error;
    }
    *nEventIndicators = INSTANCE->model->info->n_event_indicators;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates)
{
    REQUIRE_STATE(FMI3_GET_NUMBER_OF_CONTINUOUS_STATES);
    if (instance_null_argument(INSTANCE, nContinuousStates, NAME_OF(FMI3_GET_NUMBER_OF_CONTINUOUS_STATES),
                               "nContinuousStates")) {
        return fmi3Error;
    }
    *nContinuousStates = INSTANCE->n_states;
    return fmi3OK;
}

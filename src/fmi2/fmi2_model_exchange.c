/* The FMI 2.0 functions of model exchange on the core of continuous_states.c:
 * the importer integrates the states the table declares with its own solver,
 * locates the sign changes of the event indicators and calls the event update
 * in event mode (docs/MODEL.md, "Model exchange"). */
#include "continuous_states.h"
#include "fmi2_layer.h"

fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    REQUIRE_STATE(FMI2_ENTER_EVENT_MODE);
    INSTANCE->state = STATE_EVENT_MODE;
    return fmi2OK;
}

/* One update makes the discrete part consistent: newDiscreteStatesNeeded is
 * false; the model has no time events. */
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *eventInfo)
{
    REQUIRE_STATE(FMI2_NEW_DISCRETE_STATES);
    if (instance_null_argument(INSTANCE, eventInfo, "fmi2NewDiscreteStates", "eventInfo")) return fmi2Error;
    fmu_event event;
    const fmu_status status = states_update_at_event(INSTANCE, &event, "fmi2NewDiscreteStates");
    eventInfo->newDiscreteStatesNeeded = fmi2False;
    eventInfo->terminateSimulation = event.terminate ? fmi2True : fmi2False;
    eventInfo->nominalsOfContinuousStatesChanged = fmi2False;
    eventInfo->valuesOfContinuousStatesChanged = event.states_changed ? fmi2True : fmi2False;
    eventInfo->nextEventTimeDefined = fmi2False;
    eventInfo->nextEventTime = 0.0;
    return fmi2_status(status);
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    REQUIRE_STATE(FMI2_ENTER_CONTINUOUS_TIME_MODE);
    INSTANCE->state = STATE_CONTINUOUS_TIME_MODE;
    return fmi2OK;
}

/* Nothing to do after a step (completedIntegratorStepNotNeeded): the states
 * need no projection, the quaternion is held on the unit sphere by its
 * derivative (docs/MODEL.md). */
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE_STATE(FMI2_COMPLETED_INTEGRATOR_STEP);
    if (instance_null_argument(INSTANCE, enterEventMode, "fmi2CompletedIntegratorStep", "enterEventMode") ||
        instance_null_argument(INSTANCE, terminateSimulation, "fmi2CompletedIntegratorStep", "terminateSimulation")) {
        return fmi2Error;
    }
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    REQUIRE_STATE(FMI2_SET_TIME);
    return fmi2_status(states_set_time(INSTANCE, time, "fmi2SetTime"));
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    REQUIRE_STATE(FMI2_SET_CONTINUOUS_STATES);
    return fmi2_status(states_set(INSTANCE, x, nx, "fmi2SetContinuousStates"));
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni)
{
    REQUIRE_STATE(FMI2_GET_EVENT_INDICATORS);
    return fmi2_status(states_get_event_indicators(INSTANCE, eventIndicators, ni, "fmi2GetEventIndicators"));
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    REQUIRE_STATE(FMI2_GET_CONTINUOUS_STATES);
    return fmi2_status(states_get(INSTANCE, x, nx, "fmi2GetContinuousStates"));
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    REQUIRE_STATE(FMI2_GET_DERIVATIVES);
    return fmi2_status(states_get_derivatives(INSTANCE, derivatives, nx, "fmi2GetDerivatives"));
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx)
{
    REQUIRE_STATE(FMI2_GET_NOMINALS_OF_CONTINUOUS_STATES);
    return fmi2_status(states_get_nominals(INSTANCE, x_nominal, nx, "fmi2GetNominalsOfContinuousStates"));
}

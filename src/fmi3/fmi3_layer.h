/* What the FMI 3.0 entry points share: the allowed states of every function
 * (FMI3_RULES, data, per interface), the macros that check them, and the
 * variables of the table as FMI 3.0 sees them (arrays, arrays.h). */
#ifndef FMI3_LAYER_H
#define FMI3_LAYER_H

#include "fmi3Functions.h"
#include "instance.h"

typedef enum {
    FMI3_SET_DEBUG_LOGGING, FMI3_ENTER_INITIALIZATION_MODE, FMI3_EXIT_INITIALIZATION_MODE,
    FMI3_ENTER_EVENT_MODE, FMI3_TERMINATE, FMI3_RESET,
    FMI3_GET_VARIABLE, FMI3_SET_VARIABLE,  /* every fmi3Get<Type> and fmi3Set<Type> */
    FMI3_GET_VARIABLE_DEPENDENCIES,        /* and fmi3GetNumberOfVariableDependencies */
    FMI3_GET_FMU_STATE, FMI3_SET_FMU_STATE, FMI3_FREE_FMU_STATE, FMI3_SERIALIZED_FMU_STATE_SIZE,
    FMI3_SERIALIZE_FMU_STATE, FMI3_DESERIALIZE_FMU_STATE,
    FMI3_GET_DIRECTIONAL_DERIVATIVE, FMI3_GET_ADJOINT_DERIVATIVE,
    FMI3_ENTER_CONFIGURATION_MODE, FMI3_EXIT_CONFIGURATION_MODE,
    FMI3_CLOCK,                            /* intervals, shifts, evaluateDiscreteStates, partitions */
    FMI3_UPDATE_DISCRETE_STATES,
    /* model exchange */
    FMI3_ENTER_CONTINUOUS_TIME_MODE, FMI3_COMPLETED_INTEGRATOR_STEP, FMI3_SET_TIME, FMI3_SET_CONTINUOUS_STATES,
    FMI3_GET_CONTINUOUS_STATE_DERIVATIVES, FMI3_GET_EVENT_INDICATORS, FMI3_GET_CONTINUOUS_STATES,
    FMI3_GET_NOMINALS_OF_CONTINUOUS_STATES, FMI3_GET_NUMBER_OF_EVENT_INDICATORS,
    FMI3_GET_NUMBER_OF_CONTINUOUS_STATES,
    /* co-simulation */
    FMI3_ENTER_STEP_MODE, FMI3_GET_OUTPUT_DERIVATIVES, FMI3_DO_STEP,
    FMI3_FUNCTION_COUNT
} fmi3_function;

/* The rule of each function: its name and the states it may be called in. */
extern const fmu_call_rule FMI3_RULES[FMI3_FUNCTION_COUNT];

#define INSTANCE ((fmu_instance *)instance)
/* Returns fmi3Error from the entry point, after logging, unless FUNCTION may be called now. */
#define REQUIRE_STATE(FUNCTION) \
    if (!instance_allows(INSTANCE, &FMI3_RULES[FUNCTION])) return fmi3Error
#define NAME_OF(FUNCTION) (FMI3_RULES[FUNCTION].name)
/* REQUIRE_STATE for one of the functions a rule covers, logged under its own NAME. */
#define REQUIRE_STATE_OF(FUNCTION, NAME) \
    if (!instance_allows(INSTANCE, &(const fmu_call_rule){NAME, FMI3_RULES[FUNCTION].co_simulation, \
                                                          FMI3_RULES[FUNCTION].model_exchange})) return fmi3Error

/* fmi3Status has the values of fmu_status from fmi3OK to fmi3Error. */
FMU_STATIC_ASSERT((int)fmi3OK == (int)FMU_OK && (int)fmi3Warning == (int)FMU_WARNING &&
                  (int)fmi3Discard == (int)FMU_DISCARD && (int)fmi3Error == (int)FMU_ERROR,
                  fmi3_status_agrees_with_fmu_status);
static inline fmi3Status fmi3_status(fmu_status status)
{
    return (fmi3Status)status;
}

/* False, after logging, unless vrs[] and values are there (or nvr is 0) and
 * vrs[] name Float64 variables (of the table, time or the event indicators)
 * of n_values values together: fmi3GetFloat64's check of its arguments. */
bool fmi3_float64_arguments_valid(fmu_instance *instance, const fmi3ValueReference vrs[], size_t nvr,
                                  const void *values, size_t n_values, const char *function);

/* Logs "<function>: not supported (<capability>)" and fails. */
fmi3Status fmi3_not_supported(fmu_instance *instance, const char *function, const char *capability);

#endif

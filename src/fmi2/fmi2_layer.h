/* What the FMI 2.0 entry points share: the allowed states of every function
 * (FMI2_RULES, data, per interface) and the macros that check them. */
#ifndef FMI2_LAYER_H
#define FMI2_LAYER_H

#include "fmi2Functions.h"
#include "instance.h"

typedef enum {
    FMI2_SET_DEBUG_LOGGING, FMI2_SETUP_EXPERIMENT, FMI2_ENTER_INITIALIZATION_MODE,
    FMI2_EXIT_INITIALIZATION_MODE, FMI2_TERMINATE, FMI2_RESET,
    FMI2_GET_REAL, FMI2_GET_INTEGER, FMI2_GET_BOOLEAN, FMI2_GET_STRING,
    FMI2_SET_REAL, FMI2_SET_INTEGER, FMI2_SET_BOOLEAN, FMI2_SET_STRING,
    FMI2_GET_FMU_STATE, FMI2_SET_FMU_STATE, FMI2_FREE_FMU_STATE, FMI2_SERIALIZED_FMU_STATE_SIZE,
    FMI2_SERIALIZE_FMU_STATE, FMI2_DESERIALIZE_FMU_STATE, FMI2_GET_DIRECTIONAL_DERIVATIVE,
    /* co-simulation */
    FMI2_SET_REAL_INPUT_DERIVATIVES, FMI2_GET_REAL_OUTPUT_DERIVATIVES, FMI2_DO_STEP, FMI2_CANCEL_STEP,
    FMI2_GET_STATUS, FMI2_GET_REAL_STATUS, FMI2_GET_INTEGER_STATUS, FMI2_GET_BOOLEAN_STATUS,
    FMI2_GET_STRING_STATUS,
    /* model exchange */
    FMI2_ENTER_EVENT_MODE, FMI2_NEW_DISCRETE_STATES, FMI2_ENTER_CONTINUOUS_TIME_MODE,
    FMI2_COMPLETED_INTEGRATOR_STEP, FMI2_SET_TIME, FMI2_SET_CONTINUOUS_STATES, FMI2_GET_EVENT_INDICATORS,
    FMI2_GET_CONTINUOUS_STATES, FMI2_GET_DERIVATIVES, FMI2_GET_NOMINALS_OF_CONTINUOUS_STATES,
    FMI2_FUNCTION_COUNT
} fmi2_function;

/* The rule of each function: its name and the states it may be called in. */
extern const fmu_call_rule FMI2_RULES[FMI2_FUNCTION_COUNT];

#define INSTANCE ((fmu_instance *)c)
/* Returns fmi2Error from the entry point, after logging, unless FUNCTION may be called now. */
#define REQUIRE_STATE(FUNCTION) \
    if (!instance_allows(INSTANCE, &FMI2_RULES[FUNCTION])) return fmi2Error
#define NAME_OF(FUNCTION) (FMI2_RULES[FUNCTION].name)

/* fmi2Status has the values of fmu_status from fmi2OK to fmi2Error. */
FMU_STATIC_ASSERT((int)fmi2OK == (int)FMU_OK && (int)fmi2Warning == (int)FMU_WARNING &&
                   (int)fmi2Discard == (int)FMU_DISCARD && (int)fmi2Error == (int)FMU_ERROR,
                   fmi2_status_agrees_with_fmu_status);
static inline fmi2Status fmi2_status(fmu_status status)
{
    return (fmi2Status)status;
}

/* The logger of fmi2Instantiate, for the instance's messages. */
void fmi2_write_log(const fmu_instance *instance, fmu_status status, const char *category, const char *message);

#endif

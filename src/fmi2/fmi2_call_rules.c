/* The FMI 2.0 state machines as data: where each function may be called, for
 * co-simulation (FMI 2.0.x, 4.2.4) and model exchange (3.2.3). A function of
 * one interface is illegal in every state of the other. */
#include "fmi2_layer.h"

#define CS_INITIALIZED (STATE_STEP_COMPLETE | STATE_STEP_FAILED | STATE_STEP_CANCELED | STATE_TERMINATED | \
                        STATE_ERROR)
#define ME_INITIALIZED (STATE_EVENT_MODE | STATE_CONTINUOUS_TIME_MODE | STATE_TERMINATED | STATE_ERROR)
#define ANY (STATE_INSTANTIATED | STATE_INITIALIZATION_MODE)
#define CS_ANY (ANY | CS_INITIALIZED | STATE_STEP_IN_PROGRESS)
#define ME_ANY (ANY | ME_INITIALIZED)
#define CS_GET (STATE_INITIALIZATION_MODE | CS_INITIALIZED)
#define ME_GET (STATE_INITIALIZATION_MODE | ME_INITIALIZED)
#define CS_STATUS (STATE_STEP_COMPLETE | STATE_STEP_IN_PROGRESS | STATE_STEP_FAILED | STATE_TERMINATED)
#define NONE 0u

const fmu_call_rule FMI2_RULES[FMI2_FUNCTION_COUNT] = {
    /* function                            name                              co-simulation   model exchange */
    [FMI2_SET_DEBUG_LOGGING] =             {"fmi2SetDebugLogging",           CS_ANY,         ME_ANY},
    [FMI2_SETUP_EXPERIMENT] =              {"fmi2SetupExperiment",           STATE_INSTANTIATED, STATE_INSTANTIATED},
    [FMI2_ENTER_INITIALIZATION_MODE] =     {"fmi2EnterInitializationMode",   STATE_INSTANTIATED, STATE_INSTANTIATED},
    [FMI2_EXIT_INITIALIZATION_MODE] =      {"fmi2ExitInitializationMode",    STATE_INITIALIZATION_MODE,
                                                                             STATE_INITIALIZATION_MODE},
    [FMI2_TERMINATE] =                     {"fmi2Terminate",                 STATE_STEP_COMPLETE | STATE_STEP_FAILED,
                                                                             STATE_EVENT_MODE | STATE_CONTINUOUS_TIME_MODE},
    [FMI2_RESET] =                         {"fmi2Reset",                     ANY | CS_INITIALIZED, ME_ANY},
    [FMI2_GET_REAL] =                      {"fmi2GetReal",                   CS_GET,         ME_GET},
    [FMI2_GET_INTEGER] =                   {"fmi2GetInteger",                CS_GET,         ME_GET},
    [FMI2_GET_BOOLEAN] =                   {"fmi2GetBoolean",                CS_GET,         ME_GET},
    [FMI2_GET_STRING] =                    {"fmi2GetString",                 CS_GET,         ME_GET},
    /* which variables may be set where: variables.c */
    [FMI2_SET_REAL] =                      {"fmi2SetReal",                   ANY | STATE_STEP_COMPLETE,
                                                                             ANY | STATE_EVENT_MODE | STATE_CONTINUOUS_TIME_MODE},
    [FMI2_SET_INTEGER] =                   {"fmi2SetInteger",                ANY | STATE_STEP_COMPLETE, ANY | STATE_EVENT_MODE},
    [FMI2_SET_BOOLEAN] =                   {"fmi2SetBoolean",                ANY | STATE_STEP_COMPLETE, ANY | STATE_EVENT_MODE},
    [FMI2_SET_STRING] =                    {"fmi2SetString",                 ANY | STATE_STEP_COMPLETE, ANY | STATE_EVENT_MODE},
    [FMI2_GET_FMU_STATE] =                 {"fmi2GetFMUstate",               ANY | CS_INITIALIZED, ME_ANY},
    [FMI2_SET_FMU_STATE] =                 {"fmi2SetFMUstate",               ANY | CS_INITIALIZED, ME_ANY},
    [FMI2_FREE_FMU_STATE] =                {"fmi2FreeFMUstate",              ANY | CS_INITIALIZED, ME_ANY},
    [FMI2_SERIALIZED_FMU_STATE_SIZE] =     {"fmi2SerializedFMUstateSize",    ANY | CS_INITIALIZED, ME_ANY},
    [FMI2_SERIALIZE_FMU_STATE] =           {"fmi2SerializeFMUstate",         ANY | CS_INITIALIZED, ME_ANY},
    [FMI2_DESERIALIZE_FMU_STATE] =         {"fmi2DeSerializeFMUstate",       ANY | CS_INITIALIZED, ME_ANY},
    [FMI2_GET_DIRECTIONAL_DERIVATIVE] =    {"fmi2GetDirectionalDerivative",  CS_GET,         ME_GET},
    [FMI2_SET_REAL_INPUT_DERIVATIVES] =    {"fmi2SetRealInputDerivatives",   ANY | STATE_STEP_COMPLETE, NONE},
    [FMI2_GET_REAL_OUTPUT_DERIVATIVES] =   {"fmi2GetRealOutputDerivatives",  CS_INITIALIZED, NONE},
    [FMI2_DO_STEP] =                       {"fmi2DoStep",                    STATE_STEP_COMPLETE, NONE},
    [FMI2_CANCEL_STEP] =                   {"fmi2CancelStep",                STATE_STEP_IN_PROGRESS, NONE},
    [FMI2_GET_STATUS] =                    {"fmi2GetStatus",                 CS_STATUS,      NONE},
    [FMI2_GET_REAL_STATUS] =               {"fmi2GetRealStatus",             CS_STATUS,      NONE},
    [FMI2_GET_INTEGER_STATUS] =            {"fmi2GetIntegerStatus",          CS_STATUS,      NONE},
    [FMI2_GET_BOOLEAN_STATUS] =            {"fmi2GetBooleanStatus",          CS_STATUS,      NONE},
    [FMI2_GET_STRING_STATUS] =             {"fmi2GetStringStatus",           CS_STATUS,      NONE},
    [FMI2_ENTER_EVENT_MODE] =              {"fmi2EnterEventMode",            NONE, STATE_EVENT_MODE | STATE_CONTINUOUS_TIME_MODE},
    [FMI2_NEW_DISCRETE_STATES] =           {"fmi2NewDiscreteStates",         NONE, STATE_EVENT_MODE},
    [FMI2_ENTER_CONTINUOUS_TIME_MODE] =    {"fmi2EnterContinuousTimeMode",   NONE, STATE_EVENT_MODE},
    [FMI2_COMPLETED_INTEGRATOR_STEP] =     {"fmi2CompletedIntegratorStep",   NONE, STATE_CONTINUOUS_TIME_MODE},
    [FMI2_SET_TIME] =                      {"fmi2SetTime",                   NONE, STATE_EVENT_MODE | STATE_CONTINUOUS_TIME_MODE},
    [FMI2_SET_CONTINUOUS_STATES] =         {"fmi2SetContinuousStates",       NONE, STATE_CONTINUOUS_TIME_MODE},
    [FMI2_GET_EVENT_INDICATORS] =          {"fmi2GetEventIndicators",        NONE, ME_GET},
    [FMI2_GET_CONTINUOUS_STATES] =         {"fmi2GetContinuousStates",       NONE, ME_GET},
    [FMI2_GET_DERIVATIVES] =               {"fmi2GetDerivatives",            NONE, ME_INITIALIZED},
    [FMI2_GET_NOMINALS_OF_CONTINUOUS_STATES] = {"fmi2GetNominalsOfContinuousStates", NONE,
                                                STATE_INSTANTIATED | ME_INITIALIZED},
};

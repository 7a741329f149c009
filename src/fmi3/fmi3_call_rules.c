/* The FMI 3.0 state machines as data: where each function may be called, for
 * co-simulation without event mode (FMI 3.0, 4.3) and model exchange (3.3).
 * A function of one interface is illegal in every state of the other; the
 * FMUs have no clocks, no structural parameters and no event mode in
 * co-simulation, so their functions are illegal everywhere. After a step
 * that ends the run (terminateSimulation, state stepFailed) only fmi3Terminate,
 * the getters, the FMU state and fmi3Reset are left. */
#include "fmi3_layer.h"

#define CS_INITIALIZED (STATE_STEP_COMPLETE | STATE_STEP_FAILED | STATE_TERMINATED | STATE_ERROR)
#define ME_INITIALIZED (STATE_EVENT_MODE | STATE_CONTINUOUS_TIME_MODE | STATE_TERMINATED | STATE_ERROR)
#define ANY (STATE_INSTANTIATED | STATE_INITIALIZATION_MODE)
#define CS_ANY (ANY | CS_INITIALIZED)
#define ME_ANY (ANY | ME_INITIALIZED)
#define CS_GET (STATE_INITIALIZATION_MODE | CS_INITIALIZED)
#define ME_GET (STATE_INITIALIZATION_MODE | ME_INITIALIZED)
#define NONE 0u

const fmu_call_rule FMI3_RULES[FMI3_FUNCTION_COUNT] = {
    /* function                              name                                co-simulation   model exchange */
    [FMI3_SET_DEBUG_LOGGING] =               {"fmi3SetDebugLogging",             CS_ANY,         ME_ANY},
    [FMI3_ENTER_INITIALIZATION_MODE] =       {"fmi3EnterInitializationMode",     STATE_INSTANTIATED, STATE_INSTANTIATED},
    [FMI3_EXIT_INITIALIZATION_MODE] =        {"fmi3ExitInitializationMode",      STATE_INITIALIZATION_MODE,
                                                                                 STATE_INITIALIZATION_MODE},
    [FMI3_ENTER_EVENT_MODE] =                {"fmi3EnterEventMode",              NONE,           STATE_CONTINUOUS_TIME_MODE},
    [FMI3_TERMINATE] =                       {"fmi3Terminate",                   STATE_STEP_COMPLETE | STATE_STEP_FAILED,
                                                                                 STATE_EVENT_MODE | STATE_CONTINUOUS_TIME_MODE},
    [FMI3_RESET] =                           {"fmi3Reset",                       CS_ANY,         ME_ANY},
    [FMI3_GET_VARIABLE] =                    {"fmi3Get<Type>",                   CS_GET,         ME_GET},
    /* which variables may be set where: variables.c */
    [FMI3_SET_VARIABLE] =                    {"fmi3Set<Type>",                   ANY | STATE_STEP_COMPLETE,
                                                                                 ANY | STATE_EVENT_MODE | STATE_CONTINUOUS_TIME_MODE},
    [FMI3_GET_VARIABLE_DEPENDENCIES] =       {"fmi3GetVariableDependencies",     CS_GET,         ME_GET},
    [FMI3_GET_FMU_STATE] =                   {"fmi3GetFMUState",                 CS_ANY,         ME_ANY},
    [FMI3_SET_FMU_STATE] =                   {"fmi3SetFMUState",                 CS_ANY,         ME_ANY},
    [FMI3_FREE_FMU_STATE] =                  {"fmi3FreeFMUState",                CS_ANY,         ME_ANY},
    [FMI3_SERIALIZED_FMU_STATE_SIZE] =       {"fmi3SerializedFMUStateSize",      CS_ANY,         ME_ANY},
    [FMI3_SERIALIZE_FMU_STATE] =             {"fmi3SerializeFMUState",           CS_ANY,         ME_ANY},
    [FMI3_DESERIALIZE_FMU_STATE] =           {"fmi3DeserializeFMUState",         CS_ANY,         ME_ANY},
    [FMI3_GET_DIRECTIONAL_DERIVATIVE] =      {"fmi3GetDirectionalDerivative",    CS_GET,         ME_GET},
    [FMI3_GET_ADJOINT_DERIVATIVE] =          {"fmi3GetAdjointDerivative",        CS_GET,         ME_GET},
    [FMI3_ENTER_CONFIGURATION_MODE] =        {"fmi3EnterConfigurationMode",      NONE,           NONE},
    [FMI3_EXIT_CONFIGURATION_MODE] =         {"fmi3ExitConfigurationMode",       NONE,           NONE},
    [FMI3_CLOCK] =                           {"fmi3 clock function",             NONE,           NONE},
    [FMI3_UPDATE_DISCRETE_STATES] =          {"fmi3UpdateDiscreteStates",        NONE,           STATE_EVENT_MODE},
    [FMI3_ENTER_CONTINUOUS_TIME_MODE] =      {"fmi3EnterContinuousTimeMode",     NONE,           STATE_EVENT_MODE},
    [FMI3_COMPLETED_INTEGRATOR_STEP] =       {"fmi3CompletedIntegratorStep",     NONE,           STATE_CONTINUOUS_TIME_MODE},
    [FMI3_SET_TIME] =                        {"fmi3SetTime",                     NONE,           STATE_EVENT_MODE | STATE_CONTINUOUS_TIME_MODE},
    [FMI3_SET_CONTINUOUS_STATES] =           {"fmi3SetContinuousStates",         NONE,           STATE_CONTINUOUS_TIME_MODE},
    [FMI3_GET_CONTINUOUS_STATE_DERIVATIVES] = {"fmi3GetContinuousStateDerivatives", NONE,        ME_INITIALIZED},
    [FMI3_GET_EVENT_INDICATORS] =            {"fmi3GetEventIndicators",          NONE,           ME_GET},
    [FMI3_GET_CONTINUOUS_STATES] =           {"fmi3GetContinuousStates",         NONE,           ME_GET},
    [FMI3_GET_NOMINALS_OF_CONTINUOUS_STATES] = {"fmi3GetNominalsOfContinuousStates", NONE,
                                                STATE_INSTANTIATED | ME_INITIALIZED},
    [FMI3_GET_NUMBER_OF_EVENT_INDICATORS] =  {"fmi3GetNumberOfEventIndicators",  NONE,           ME_ANY},
    [FMI3_GET_NUMBER_OF_CONTINUOUS_STATES] = {"fmi3GetNumberOfContinuousStates", NONE,           ME_ANY},
    [FMI3_ENTER_STEP_MODE] =                 {"fmi3EnterStepMode",               NONE,           NONE},
    /* step mode and terminated, as the getters */
    [FMI3_GET_OUTPUT_DERIVATIVES] =          {"fmi3GetOutputDerivatives",        CS_INITIALIZED, NONE},
    [FMI3_DO_STEP] =                         {"fmi3DoStep",                      STATE_STEP_COMPLETE, NONE},
};

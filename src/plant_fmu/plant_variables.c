/* The variable table of the SpacecraftPlant FMU: the only source of its value
 * references, names, units, start values and modelDescription.xml, and (FMU_TERMINALS)
 * of its terminalsAndIcons.xml. */
#include "model_guid.h"
#include "plant_model.h"
#include "plant_variables.h"

#define FMU_DATA plant_data

static const fmu_variable VARIABLES[] = {PLANT_VARIABLE_TABLE("", , FMU_REAL_INTERPOLATED_INPUT)};

const fmu_model_info FMU_MODEL_INFO = {
    .model_identifier = "SpacecraftPlant",
    .guid = MODEL_GUID,
    .description = "Rigid spacecraft on a circular orbit: Euler's equation (28) with gravity-gradient torque "
                   "and attitude kinematics in one of four parameter sets (Volosov & Shevchenko 2021)",
    .default_stop_time = 100.0,
    .default_step_size = 0.1,
    .data_size = sizeof(plant_data),
    .variables = VARIABLES,
    .n_variables = FMU_COUNT(VARIABLES),
    .enum_types = ENUMERATION_TYPES,
    .n_enum_types = FMU_COUNT(ENUMERATION_TYPES),
    .n_event_indicators = PLANT_EVENT_INDICATORS,
};

static const fmu_terminal TERMINALS[] = {PLANT_TERMINAL_TABLE()};

const fmu_terminal_list FMU_TERMINALS = {TERMINALS, FMU_COUNT(TERMINALS)};

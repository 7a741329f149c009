/* One FMU instance as the generic layer sees it: the FMI 2.0 co-simulation
 * state machine, time, logging and the model's plain data. No global state:
 * instances are independent. */
#ifndef INSTANCE_H
#define INSTANCE_H

#include <stdbool.h>

#include "fmi2Functions.h"
#include "fmu_model.h"
#include "log_categories.h"

/* The states of the FMI 2.0 co-simulation state machine, as bits. */
typedef enum {
    STATE_START_AND_END = 1 << 0,
    STATE_INSTANTIATED = 1 << 1,
    STATE_INITIALIZATION_MODE = 1 << 2,
    STATE_STEP_COMPLETE = 1 << 3,
    STATE_STEP_IN_PROGRESS = 1 << 4,
    STATE_STEP_FAILED = 1 << 5,
    STATE_STEP_CANCELED = 1 << 6,
    STATE_TERMINATED = 1 << 7,
    STATE_ERROR = 1 << 8,
    STATE_FATAL = 1 << 9
} instance_state;

struct fmu_instance {
    const fmu_model *model;
    char *name;
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment environment;
    bool logging_on;
    unsigned debug_categories;  /* categories enabled by fmi2SetDebugLogging */
    instance_state state;
    double time;                /* s */
    bool stop_time_defined;
    double stop_time;           /* s */
    bool outputs_stale;         /* inputs or state changed since outputs were computed */
    void *data;                 /* model data: model->info->data_size bytes */
    void *rollback;             /* the data before the step under way */
    void **saved_states;        /* FMU states handed out and not yet freed */
    size_t n_saved_states;
    size_t saved_states_capacity;
};

fmu_instance *instance_create(const fmu_model *model, const char *name, fmi2CallbackLogger logger,
                              fmi2ComponentEnvironment environment, bool logging_on);
void instance_free(fmu_instance *instance);

/* Start values of every variable from the table. */
void instance_set_start_values(fmu_instance *instance);

/* True when the call is allowed in the current state; otherwise logs
 * "<function>: illegal call in state <state>". NULL instance: false. */
bool instance_allows(fmu_instance *instance, unsigned allowed_states, const char *function);

/* Recompute the outputs when they are stale (after the start values in
 * initialization mode); fmi2Error when the model fails or an output is not finite. */
fmi2Status instance_update_outputs(fmu_instance *instance, const char *function);

/* Status of the model mapped to FMI, moving to the error state on an error. */
fmi2Status instance_status(fmu_instance *instance, fmu_status status);

void instance_log(const fmu_instance *instance, fmi2Status status, const char *format, ...)
    FMU_PRINTF_FORMAT(3, 4);

const char *instance_state_name(instance_state state);

#endif

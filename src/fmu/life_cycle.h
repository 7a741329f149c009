/* The life-cycle steps every FMI edition shares, in no edition's terms:
 * debug logging, the experiment's times, leaving initialization, and a
 * co-simulation step with its rollback. The caller has checked the state
 * machine; every refusal is logged and, when an error, moves the instance to
 * the error state. */
#ifndef LIFE_CYCLE_H
#define LIFE_CYCLE_H

#include "instance.h"

/* Debug logging on or off for the categories named (none: all of them); an
 * unknown name is a warning. */
fmu_status life_cycle_set_debug_logging(fmu_instance *instance, bool logging_on, size_t n_categories,
                                        const char *const categories[], const char *function);

/* The importer's relative tolerance when tolerance_defined (in (0, 1)), the start
 * time and, when stop_time_defined, the stop time (finite, not before the start). */
fmu_status life_cycle_setup_experiment(fmu_instance *instance, bool tolerance_defined, double tolerance,
                                       double start_time, bool stop_time_defined, double stop_time,
                                       const char *function);

/* Into initializationMode, the outputs to be computed again. */
void life_cycle_enter_initialization(fmu_instance *instance);

/* The start, the outputs; then stepComplete (co-simulation) or eventMode (model exchange). */
fmu_status life_cycle_exit_initialization(fmu_instance *instance, const char *function);

/* Back to instantiated with the table's start values. */
void life_cycle_reset(fmu_instance *instance);

/* One communication step from `time` (the FMU's time) by `step`: the model's
 * do_step, the data restored when it discards or fails (the FMU then stays at
 * `time`; a discard leaves it in stepFailed). */
fmu_status life_cycle_do_step(fmu_instance *instance, double time, double step, const char *function);

#endif

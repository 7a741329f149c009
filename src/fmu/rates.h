/* Input and output derivatives of co-simulation (FMI 2.0 4.2.1; FMI 3.0 has
 * fmi3GetOutputDerivatives, but no input derivatives) in no edition's terms:
 * the first time derivative of the variables whose table entry has a rate.
 * An input's rate is the importer's slope of it over the next step (the
 * model interpolates value + rate (t - t_k)); it is 0 again after every step.
 * An output's rate is its derivative along the motion at the current time,
 * computed by the model's output_rates callback. Order 1 only. The caller
 * has checked the state machine. */
#ifndef RATES_H
#define RATES_H

#include "instance.h"

/* values[i] = the rate of output vr[i]; order[i] must be 1. */
fmu_status rates_get_outputs(fmu_instance *instance, const unsigned vr[], size_t nvr, const int order[],
                             double values[], const char *function);

/* The rate of input vr[i] is values[i] over the next step; order[i] must be 1.
 * Every value is checked first; nothing changes when one is refused. */
fmu_status rates_set_inputs(fmu_instance *instance, const unsigned vr[], size_t nvr, const int order[],
                            const double values[], const char *function);

/* Every input rate back to 0: the slopes given hold for one step. */
void rates_clear_inputs(fmu_instance *instance);

#endif

/* Get and set of variables through the model's variable table, in no FMI
 * edition's types: Real values are double, Integer, Enumeration and Boolean
 * values int. The caller has checked the state machine. */
#ifndef VARIABLES_H
#define VARIABLES_H

#include "instance.h"

/* values[i] of the variable vr[i], read as `type`; the outputs (and, when one
 * is asked for, the derivatives) computed first when stale. */
fmu_status variables_get(fmu_instance *instance, const unsigned vr[], size_t nvr, fmu_type type, void *values,
                         const char *function);

/* FMU_OK when values[i] may be stored in vr[i], every i (state, causality,
 * value); otherwise the refusal logged and FMU_ERROR. */
fmu_status variables_check(fmu_instance *instance, const unsigned vr[], size_t nvr, fmu_type type,
                           const void *values, const char *function);

/* Stores values[i] in vr[i] after checking them all (variables_check). */
fmu_status variables_set(fmu_instance *instance, const unsigned vr[], size_t nvr, fmu_type type,
                         const void *values, const char *function);

/* No variable of these FMUs is a String: any value reference is refused. */
fmu_status variables_refuse_strings(fmu_instance *instance, const unsigned vr[], size_t nvr, const void *values,
                                    const char *function);

#endif

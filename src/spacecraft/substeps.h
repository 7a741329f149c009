/* A communication step cut into equal sub-steps no longer than a given one:
 * the plant's RK4 steps (internalStep) and the closed loop's exchanges
 * (loopStep). */
#ifndef SUBSTEPS_H
#define SUBSTEPS_H

#include <stdbool.h>

#include "fmu_model.h"

enum { MAX_SUBSTEPS_PER_CALL = 10000000 };

/* *count = ceil(step / longest), at least 1, a quotient within 1e-6 of a whole
 * number taken as that number; `name` is the parameter that gives `longest`
 * (s). False, logged as an error, above MAX_SUBSTEPS_PER_CALL. */
bool substep_count(const fmu_instance *instance, const char *name, double step, double longest, int *count);

#endif

/* The variables the FMI 3.0 edition declares beyond the table: after its last
 * entry the independent variable time, then (model exchange's) event
 * indicators as one Float64 array. */
#ifndef FMI3_EXTRA_VARIABLES_H
#define FMI3_EXTRA_VARIABLES_H

#include "fmu_model.h"

static inline size_t fmi3_time_vr(const fmu_model_info *info)
{
    return info->n_variables;
}

/* only when info->n_event_indicators > 0 */
static inline size_t fmi3_event_indicators_vr(const fmu_model_info *info)
{
    return info->n_variables + 1;
}

#endif

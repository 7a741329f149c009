#include "substeps.h"

#include <math.h>

bool substep_count(const fmu_instance *instance, const char *name, double step, double longest, int *count)
{
    /* a quotient within 1e-6 of a whole number is that number: a step computed as a
     * difference of absolute times, t_{k+1} - t_k, is off by about ulp(t) / step
     * (3e-12 relative at t = 128 s with H = 0.01 s, 2e-7 at t = 1e7 s), which must
     * not add a sub-step */
    const double n = ceil(step / longest - 1e-6);
    if (!(n <= MAX_SUBSTEPS_PER_CALL)) {
        fmu_log(instance, FMU_ERROR, "a communication step of %g s needs %g steps of %s = %g s (at most %d)", step,
                n, name, longest, MAX_SUBSTEPS_PER_CALL);
        return false;
    }
    *count = n < 1.0 ? 1 : (int)n;
    return true;
}

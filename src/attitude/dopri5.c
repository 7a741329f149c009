#include "dopri5.h"

#include <math.h>

/* Dormand & Prince (1980): the nodes c, the stages a, the fifth-order weights b
 * and the differences e = b - b* to the fourth-order ones. */
static const double C[7] = {0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0};
static const double A[7][6] = {
    {0},
    {1.0 / 5.0},
    {3.0 / 40.0, 9.0 / 40.0},
    {44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0},
    {19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0},
    {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0},
    {35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0},
};
static const double E[7] = {71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
                            22.0 / 525.0, -1.0 / 40.0};

enum { MAX_STAGES = 7 };

/* The fifth-order x_new from x over step h and the RMS of its scaled error estimate. */
static double attempt(rk4_rhs rhs, const void *context, int size, double time, double h, const double x[],
                      double x_new[], const dopri5_control *control)
{
    double k[MAX_STAGES][RK4_MAX_STATES], stage[RK4_MAX_STATES];
    rhs(time, x, k[0], context);
    for (int s = 1; s < MAX_STAGES; s++) {
        for (int i = 0; i < size; i++) {
            double sum = 0.0;
            for (int j = 0; j < s; j++) sum += A[s][j] * k[j][i];
            stage[i] = x[i] + h * sum;
        }
        if (s == MAX_STAGES - 1) {
            for (int i = 0; i < size; i++) x_new[i] = stage[i];  /* the last stage is the solution (FSAL) */
        }
        rhs(time + C[s] * h, stage, k[s], context);
    }
    double sum = 0.0;
    for (int i = 0; i < size; i++) {
        double error = 0.0;
        for (int s = 0; s < MAX_STAGES; s++) error += E[s] * k[s][i];
        const double tolerance = control->relative_tolerance *
                                 fmax(control->scale[i], fmax(fabs(x[i]), fabs(x_new[i])));
        const double ratio = h * error / tolerance;
        sum += ratio * ratio;
    }
    return sqrt(sum / size);
}

bool dopri5_advance(rk4_rhs rhs, const void *context, int size, double *time, double end_time, double x[],
                    dopri5_control *control, int *rejected)
{
    const double interval = end_time - *time, smallest = 1e-12 * fmax(interval, 1e-300);
    for (;;) {
        double h = fmin(control->step, end_time - *time);
        const bool last = h >= end_time - *time;
        double x_new[RK4_MAX_STATES];
        const double error = attempt(rhs, context, size, *time, h, x, x_new, control);
        if (!isfinite(error)) {
            if (!(h > smallest)) return false;
            control->step = 0.25 * h;
            ++*rejected;
            continue;
        }
        /* the usual controller: 0.9 (1 / error)^(1/5), growth between 1/5 and 5; the
         * power as expm1 and log1p, whose symbols glibc has not versioned anew (pow,
         * exp and log have 2.29 versions: tests/test_platforms.py keeps 2.17) */
        const double factor =
            fmin(5.0, fmax(0.2, 0.9 * (1.0 + expm1(-0.2 * log1p(fmax(error, 1e-10) - 1.0)))));
        if (error <= 1.0) {
            for (int i = 0; i < size; i++) x[i] = x_new[i];
            *time = last ? end_time : *time + h;
            /* a last step cut short does not shrink the next one */
            control->step = last && h < control->step ? fmax(control->step, h * factor) : h * factor;
            return true;
        }
        if (!(h * factor > smallest)) return false;
        control->step = h * factor;
        ++*rejected;
    }
}

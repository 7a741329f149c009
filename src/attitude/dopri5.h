/* The embedded Runge-Kutta pair of Dormand and Prince, 5(4), with error
 * control: the plant's integrator when the importer gives a tolerance. Like
 * rk4.h it knows no right-hand side; it takes the same ones. */
#ifndef DOPRI5_H
#define DOPRI5_H

#include <stdbool.h>

#include "rk4.h"

typedef struct {
    double relative_tolerance;
    const double *scale;    /* per state: the magnitude below which the error is absolute */
    double step;            /* s: the next step to try, adapted as the steps go (> 0) */
} dopri5_control;

/* One accepted step of the fifth-order solution from *time towards end_time, in
 * place: steps are tried and shortened until the estimated local error is
 * within relative_tolerance * max(|x|, scale) in the RMS norm; *time advances
 * by the step taken, control->step becomes the next one to try. *rejected
 * counts the steps refused. False when the step falls below 1e-12 of the
 * interval (the error cannot be met, or the state is not finite). */
bool dopri5_advance(rk4_rhs rhs, const void *context, int size, double *time, double end_time, double x[],
                    dopri5_control *control, int *rejected);

#endif

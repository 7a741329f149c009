/* AttitudeController: the decomposition controller of the paper for a
 * constant attitude or an Euler-angle program, in any of the four
 * parameter sets. Plain data only: the generic layer copies it as the FMU
 * state. */
#ifndef CONTROLLER_H
#define CONTROLLER_H

#include "decomposition_law.h"

typedef struct {
    /* inputs: the measured attitude in every set (only the law's is read) and rate */
    double phi[3];               /* rad */
    double lambda[4];
    double q[3];
    double sigma[3];
    double omega[3];             /* rad/s, absolute, body axes */
    /* parameters */
    int law_set;                 /* attitude_set */
    law_parameters law;
    double mu;                   /* m3/s2 */
    double radius;               /* m */
    orbit_model orbit;           /* reference_frame set as a parameter, the rest derived */
    double phi_target[3];        /* rad */
    double lambda_target[4];
    double q_target[3];
    double sigma_target[3];
    int program;                 /* Boolean */
    double phi_amplitude[3];     /* rad */
    double phi_period[3];        /* s */
    double phi_phase[3];         /* rad */
    double gamma_max;            /* rad */
    double q_norm_max;
    /* outputs */
    law_result result;
    double phi_s[3];             /* rad */
    double attitude_error;       /* rad */
    /* the output derivatives along the motion */
    double m_c_rate[3];          /* N.m/s */
    double omega_c_rate[3];      /* rad/s2 */
    /* derived when leaving initialization mode */
    double lambda_target_unit[4];
    double inertia_inverse[3][3];   /* of law.inertia */
} controller_data;

#endif

/* The paper's decomposition method for any parameter set: a kinematic loop
 * picks the required rate omega_C, a dynamic loop the torque M_C
 * (docs/MODEL.md, "Controller"). */
#ifndef DECOMPOSITION_LAW_H
#define DECOMPOSITION_LAW_H

#include "attitude.h"
#include "target_program.h"

typedef struct {
    double tau;                       /* s, time constant of both loops */
    double inertia[3][3];             /* kg.m2, the controller's model */
    int feedforward;                  /* Boolean: use domega_C/dt, else 0 */
    int compensate_gravity_gradient;  /* Boolean: include -M_g */
} law_parameters;

typedef struct {
    double omega_c[3];      /* rad/s */
    double omega_c_dot[3];  /* rad/s2; 0 without feed-forward */
    double m_c[3];          /* N.m */
    double v_c;             /* kinematic Lyapunov function (29), (39) */
    double v_d;             /* dynamic Lyapunov function (33), rad2/s2 */
    double v_d_j;           /* its J-weighted form (P.4), J */
} law_result;

typedef struct {
    double n;               /* orbit rate, rad/s */
    double omega0[3];       /* reference frame rate, rad/s, reference axes */
    int reference_frame;    /* reference_frame of dynamics.h */
} orbit_model;

void decomposition_law(const attitude_parameterization *set, const law_parameters *law, const orbit_model *orbit,
                       const double p[], const double omega[3], const attitude_target *target, double time,
                       law_result *result);

#endif

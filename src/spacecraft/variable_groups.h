/* The groups of known variables (inputs and continuous states) the models'
 * tables share, for the dependencies of ModelStructure: the plant's states
 * and the controller's measured inputs of the same quantity are one group, so
 * that in the closed loop (src/loop_fmu) the controller's outputs depend on
 * the plant's states. */
#ifndef VARIABLE_GROUPS_H
#define VARIABLE_GROUPS_H

enum {
    GROUP_TORQUE = 1 << 0,    /* the control torque M_c */
    GROUP_ATTITUDE = 1 << 1,  /* the attitude, in any parameter set */
    GROUP_RATE = 1 << 2       /* the angular rate omega */
};

#endif

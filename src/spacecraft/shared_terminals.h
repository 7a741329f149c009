/* The signatures (terminals.h: name, terminalKind, matchingRule, description)
 * of the terminals SpacecraftPlant and AttitudeController both declare, each
 * side with its own variables of the same names, so that a terminal-aware
 * importer connects the plant and the controller terminal by terminal, member
 * by member name ("plug": all members present on both sides). */
#ifndef SHARED_TERMINALS_H
#define SHARED_TERMINALS_H

#define ATTITUDE_MEASUREMENT_TERMINAL "attitudeMeasurement", "org.attitude-fmu.AttitudeMeasurement", "plug", \
    "the attitude in every parameter set (Phi, Lambda, q, sigma) and the absolute angular rate omega: " \
    "outputs of the plant, inputs of the controller"
#define TORQUE_COMMAND_TERMINAL "torqueCommand", "org.attitude-fmu.TorqueCommand", "plug", \
    "the control torque M_c, body axes: output of the controller, input of the plant"
#define INERTIA_TERMINAL "inertia", "org.attitude-fmu.Inertia", "plug", \
    "the inertia tensor J, the plant's and the controller's model of it: parameters an importer can ask " \
    "for once and propagate"
#define ORBIT_TERMINAL "orbit", "org.attitude-fmu.Orbit", "plug", \
    "the circular orbit (mu, R) and the frame the attitude is given relative to: parameters an importer can " \
    "ask for once and propagate"

#endif
